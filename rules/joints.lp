% joints.lp -- what a joint in the model means for the kinematics.
%
% A joint J moves its "of" frame relative to its "wrt" frame, read off the joint's origin-offset
% (a Position of the child-side origin w.r.t. the parent-side origin); at q = 0 the frames coincide.
%
% Input facts (translator):
%   joint(J). revolute(J). prismatic(J). free_flyer(J). spherical(J). continuous(J). attachment(J, F).
%   common_axis(J, L). line(L, V). mimic_joint(F, L).
%   origin_offset(J, O). position(O, OfPoint, WrtPoint). frame(F). frame_origin(F, P).
%   frame_axis(F, Axis, V). direction_coord(D, V, SeenBy). principal_direction(D, Axis, Sign).
%   simplex(B, S). body(B).

% joint_kind(J, K): J is a joint of kind K: revolute | prismatic (one DoF about or along its axis), or
% free (a free flyer: six DoF, motion subspace the identity, no axis; a floating base), or spherical (a
% ball joint: three rotational DoF, S = [I3; 0], no axis; the free flyer's rotational half).
joint_kind(J, revolute)  :- joint(J), revolute(J).
joint_kind(J, prismatic) :- joint(J), prismatic(J), not revolute(J).
joint_kind(J, free)      :- joint(J), free_flyer(J), not revolute(J), not prismatic(J).
joint_kind(J, spherical) :- joint(J), spherical(J), not revolute(J), not prismatic(J), not free_flyer(J).

% continuous_joint(J): J is a revolute joint without bounds (URDF "continuous", kl:continuous; Pinocchio's
% JointModelRevoluteUnbounded): q holds (cos q, sin q) of its angle q, as given (not normalised), and
% its kernels read them instead of computing them. A mimic follower has no coordinates (mimic.lp): its
% angle is computed from its leader's, whatever its bounds.
continuous_joint(J) :- joint_kind(J, revolute), continuous(J), not mimic_joint(J, _).

% joint_dof(J, NQ, NV): J has NQ configuration coordinates and NV velocity DoF (the sizes of its slices
% of q and of qd, qdd, tau): 1, 1 for a one-DoF joint; 2, 1 for a continuous joint (cos, sin); 7, 6
% for a free flyer (position, quaternion); 4, 3 for a spherical joint (quaternion; angular velocity).
joint_dof(J, 1, 1) :- joint_kind(J, revolute), not continuous_joint(J).
joint_dof(J, 2, 1) :- continuous_joint(J).
joint_dof(J, 1, 1) :- joint_kind(J, prismatic).
joint_dof(J, 7, 6) :- joint_kind(J, free).
joint_dof(J, 4, 3) :- joint_kind(J, spherical).

% in_body(F, B): frame F is one of the simplices of rigid body B.
in_body(F, B) :- simplex(B, F), frame(F), body(B).

% joint_of(J, F) / joint_wrt(J, F): J moves attachment frame F (of) w.r.t. attachment frame F (wrt).
joint_of(J, F)  :- joint(J), origin_offset(J, O), position(O, P, _), attachment(J, F), frame_origin(F, P).
joint_wrt(J, F) :- joint(J), origin_offset(J, O), position(O, _, P), attachment(J, F), frame_origin(F, P).

% axis_candidate(J, A): the common axis of J, as seen by one of its attachments:
%   principal(Axis, Sign) for +-x/y/z (fast paths), dir(D) for a general unit direction coordinate D.
axis_candidate(J, principal(Ax, 1)) :- common_axis(J, L), line(L, V), frame_axis(F, Ax, V), attachment(J, F).
axis_candidate(J, principal(Ax, S)) :- common_axis(J, L), line(L, V), direction_coord(D, V, F), attachment(J, F),
                                       principal_direction(D, Ax, S).
axis_candidate(J, dir(D)) :- common_axis(J, L), line(L, V), direction_coord(D, V, F), attachment(J, F),
                             not principal_direction(D, _, _).

% joint_axis(J, A): the axis used for J; a principal axis wins over a general direction, ties by term order.
has_principal_axis(J) :- axis_candidate(J, principal(_, _)).
joint_axis(J, A) :- joint(J), has_principal_axis(J), A = #min{ principal(X, S) : axis_candidate(J, principal(X, S)) }.
joint_axis(J, A) :- joint(J), not has_principal_axis(J), axis_candidate(J, dir(_)),
                    A = #min{ dir(D) : axis_candidate(J, dir(D)) }.

% -- model errors: error(Code, Id, Detail) -------------------------------------------------------------
has_axis(J) :- joint_axis(J, _).
error(missing_axis, J, none) :- joint(J), not has_axis(J), not free_flyer(J), not spherical(J).
error(free_flyer_axis, J, none) :- free_flyer(J), has_axis(J).
error(spherical_axis, J, none) :- spherical(J), has_axis(J).
error(spherical_kind, J, none) :- spherical(J), free_flyer(J).
error(conflicting_axis, J, none) :- joint(J), #count{ A : axis_candidate(J, A), A = principal(_, _) } > 1.
error(unknown_frame, J, F) :- attachment(J, F), not frame(F).
error(attachment_count, J, N) :- joint(J), N = #count{ F : attachment(J, F) }, N != 2.
has_of(J) :- joint_of(J, _).
has_wrt(J) :- joint_wrt(J, _).
error(missing_origin_offset, J, none) :- joint(J), not has_of(J).
error(missing_origin_offset, J, none) :- joint(J), not has_wrt(J).
error(continuous_kind, J, none) :- continuous(J), joint(J), not revolute(J).
error(unknown_kind, J, none) :- joint(J), not revolute(J), not prismatic(J), not free_flyer(J), not spherical(J).
error(joint_within_body, J, B) :- joint_of(J, F1), joint_wrt(J, F2), in_body(F1, B), in_body(F2, B).
error(frame_in_two_bodies, F, B2) :- in_body(F, B1), in_body(F, B2), B1 < B2.
