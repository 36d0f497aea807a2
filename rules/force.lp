% force.lp -- recursive Newton-Euler, inward sweep (Featherstone's RNEA).
%
%   wrench(R)  = I(R) acc(R) + twist(R) x* I(R) twist(R)     outward, per segment
%   wrench(Rp) += rel(R)^-* wrench(R)                          inward, every child accumulated
%   tau(J)     = S^T wrench(R)                                  R the segment J moves
% Gravity enters as the base acceleration (acc(root) = -g).

var(wrench(R), wrench, 6) :- segment_ref(R), not frame_root.     % root: policy_frame.lp
var(tau(J), joint_force, N) :- tree_joint(J), joint_dof(J, _, N).

closure(body_wrench(R), body_wrench) :- seg_parent(R, _), active(force), not frame_root.
arg(body_wrench(R), inertia, inertia(R)) :- seg_parent(R, _), active(force).
arg(body_wrench(R), twist, twist(R)) :- seg_parent(R, _), active(force).
arg(body_wrench(R), acc, acc(R)) :- seg_parent(R, _), active(force).
arg(body_wrench(R), out, wrench(R)) :- seg_parent(R, _), active(force).

% Accumulation into the parent; the root segment's wrench is not needed by any torque.
closure(wrench_up(R), wrench_to_parent) :- seg_parent(R, Rp), seg_parent(Rp, _), active(force), not frame_root.
arg(wrench_up(R), rel, V) :- closure(wrench_up(R), _), rel_of(R, V).
arg(wrench_up(R), child, wrench(R)) :- closure(wrench_up(R), _).
arg(wrench_up(R), parent, wrench(Rp)) :- closure(wrench_up(R), _), seg_parent(R, Rp).

closure(torque(J), joint_torque) :- seg_joint(_, J, _, _), active(force), not frame_root.
arg(torque(J), wrench, wrench(R)) :- seg_joint(R, J, _, _), active(force).
arg(torque(J), out, tau(J)) :- seg_joint(_, J, _, _), active(force).
variant(torque(J), V, X) :- seg_joint(R, J, _, _), seg_variant(R, V, X), active(force).

site(body_wrench(R), R, outward, 5) :- closure(body_wrench(R), _).
site(torque(J), R, inward, 1) :- closure(torque(J), _), seg_joint(R, J, _, _).
site(wrench_up(R), R, inward, 2) :- closure(wrench_up(R), _).

% External wrenches (query drivers, external.lp) act on their segments: the joints need that much
% less torque. wrench(R) -= fseg(K) right after the body wrench, before any accumulation.
rnea_external(K, R) :- ext_wrench(K, _, R), active(force).
closure(external_wrench(K), wrench_subtract) :- rnea_external(K, _).
arg(external_wrench(K), in, fseg(K)) :- rnea_external(K, _).
arg(external_wrench(K), out, wrench(R)) :- rnea_external(K, R).
site(external_wrench(K), R, outward, 7) :- rnea_external(K, R).
