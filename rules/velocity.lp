% velocity.lp -- forward velocity kinematics: the twist of every segment w.r.t. the root,
% expressed in the segment's reference frame (reference point: its origin).
%
%   twist(R) = rel(R)^-1 twist(Rp) + S qd       S = [axis; 0] (revolute) or [0; axis] (prismatic), or
%                                               for a free flyer the identity (its qd = [v; w] in
%                                               Pinocchio's order, swapped into [w; v] by its kernels)
%   twist(F) = C(F)^-1 twist(R)                  a frame F of segment R, on demand
% The root does not move: twist(root) is zero.

var(twist(R), twist, 6) :- segment_ref(R), not frame_root.     % root: policy_frame.lp
var(qd(J), joint_velocity, N) :- tree_joint(J), joint_dof(J, _, N).
var(twist_frame(F), twist, 6) :- seg(F, R), F != R, not frame_root.
constant(twist(R), zero) :- root(R), segment_ref(R).

closure(twist_segment(R), twist_outward) :- seg_parent(R, _), active(velocity), not frame_root.
arg(twist_segment(R), rel, V) :- seg_parent(R, _), active(velocity), rel_of(R, V).
arg(twist_segment(R), parent, twist(Rp)) :- seg_parent(R, Rp), active(velocity).
arg(twist_segment(R), qd, qd(J)) :- seg_joint(R, J, _, _), active(velocity).
arg(twist_segment(R), out, twist(R)) :- seg_parent(R, _), active(velocity).
variant(twist_segment(R), V, X) :- seg_variant(R, V, X), active(velocity).

closure(twist_frame(F), twist_to_frame) :- seg(F, R), F != R, active(velocity), not frame_root.
arg(twist_frame(F), offset, const_pose(F)) :- seg(F, R), F != R, active(velocity).
arg(twist_frame(F), twist, twist(R)) :- seg(F, R), F != R, active(velocity).
arg(twist_frame(F), out, twist_frame(F)) :- seg(F, R), F != R, active(velocity).

site(twist_segment(R), R, outward, 3) :- closure(twist_segment(R), _).
site(twist_frame(F), R, outward, 9) :- closure(twist_frame(F), _), seg(F, R).
