% acceleration.lp -- forward acceleration kinematics: spatial acceleration of every segment,
% expressed in its reference frame (Featherstone's a_i).
%
%   acc(R) = rel(R)^-1 acc(Rp) + S qdd + twist(R) x (S qd)
%   acc(F) = C(F)^-1 acc(R)                      a frame F of segment R, on demand
% acc(root) is the base acceleration of the query (zero when absent; RNEA puts -gravity there; a runtime
% parameter with policy parameters=runtime, policy_parameters.lp).

var(acc(R), acceleration, 6) :- segment_ref(R), not frame_root.     % root: policy_frame.lp
var(qdd(J), joint_acceleration, N) :- tree_joint(J), joint_dof(J, _, N).
constant(acc(R), base_acceleration(A)) :- root(R), segment_ref(R), base_acceleration(_, A), not runtime_base(R).
has_base_acceleration :- base_acceleration(_, _).
constant(acc(R), zero) :- root(R), segment_ref(R), not has_base_acceleration.

closure(acc_segment(R), acc_outward) :- seg_parent(R, _), active(acceleration), not frame_root.
arg(acc_segment(R), rel, V) :- seg_parent(R, _), active(acceleration), rel_of(R, V).
arg(acc_segment(R), parent, acc(Rp)) :- seg_parent(R, Rp), active(acceleration).
arg(acc_segment(R), twist, twist(R)) :- seg_parent(R, _), active(acceleration).
arg(acc_segment(R), qd, qd(J)) :- seg_joint(R, J, _, _), active(acceleration).
arg(acc_segment(R), qdd, qdd(J)) :- seg_joint(R, J, _, _), active(acceleration).
arg(acc_segment(R), out, acc(R)) :- seg_parent(R, _), active(acceleration).
variant(acc_segment(R), V, X) :- seg_variant(R, V, X), active(acceleration).

site(acc_segment(R), R, outward, 4) :- closure(acc_segment(R), _).

% acc(F) = C(F)^-1 acc(R): a frame F of segment R, on demand (a constant offset moves a spatial
% acceleration as it moves a twist).
var(acc_frame(F), acceleration, 6) :- seg(F, R), F != R, not frame_root.
closure(acc_frame(F), twist_to_frame) :- seg(F, R), F != R, active(acceleration), not frame_root.
arg(acc_frame(F), offset, const_pose(F)) :- closure(acc_frame(F), _).
arg(acc_frame(F), twist, acc(R)) :- closure(acc_frame(F), _), seg(F, R).
arg(acc_frame(F), out, acc_frame(F)) :- closure(acc_frame(F), _).
site(acc_frame(F), R, outward, 9) :- closure(acc_frame(F), _), seg(F, R).

% The base acceleration must be a known acceleration-twist coordinate seen by a frame of the root segment.
error(unknown_base_acceleration, A, none) :- base_acceleration(_, A), not acceleration_coord(A, _).
error(base_acceleration_frame, A, F) :- base_acceleration(_, A), acceleration_coord(A, F), root(R), not seg(F, R).
