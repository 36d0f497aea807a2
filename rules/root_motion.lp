% root_motion.lp -- the moving segments' motion in root coordinates (Pinocchio's WORLD: root axes, the
% root's origin), for the frame rates that stand on it (jacobian_dot.lp, frame_derivatives.lp).
% Screws [angular; linear] (dyn2b); a joint of n DoF has n columns (columns.lp).
%
%   root_twist(R) = root_twist(Rp) + col(R) qd(R)                      zero at the root
%   col_rate(R)   = root_twist(R) xm col(R)                             d/dt col(R): it moves with R
%   root_acc(R)   = root_acc(Rp) + col(R) qdd(R) + col_rate(R) qd(R)   zero at the root (no gravity)
% Rp is R's parent segment. Derived for every moving segment when active(root_motion); the outputs'
% demand (demand.lp) keeps those of the frames' chains.

active(columns) :- active(root_motion).

var(root_twist(R), twist_root, 6) :- segment_ref(R), active(root_motion).
constant(root_twist(R), zero) :- root(R), segment_ref(R), active(root_motion).
var(col_rate(R), twist_root, 6 * D) :- seg_parent(R, _), seg_nv(R, D), active(root_motion).
var(root_acc(R), acceleration_root, 6) :- segment_ref(R), active(root_motion).
constant(root_acc(R), zero) :- root(R), segment_ref(R), active(root_motion).

closure(root_twist_of(R), root_twist) :- seg_parent(R, _), active(root_motion).
arg(root_twist_of(R), parent, root_twist(Rp)) :- closure(root_twist_of(R), _), seg_parent(R, Rp).
arg(root_twist_of(R), col, col(R)) :- closure(root_twist_of(R), _).
arg(root_twist_of(R), qd, qd(J)) :- closure(root_twist_of(R), _), seg_joint(R, J, _, _).
arg(root_twist_of(R), out, root_twist(R)) :- closure(root_twist_of(R), _).
variant(root_twist_of(R), n, D) :- closure(root_twist_of(R), _), seg_nv(R, D).

closure(col_rate_of(R), column_rates) :- seg_parent(R, _), active(root_motion).
arg(col_rate_of(R), twist, root_twist(R)) :- closure(col_rate_of(R), _).
arg(col_rate_of(R), col, col(R)) :- closure(col_rate_of(R), _).
arg(col_rate_of(R), out, col_rate(R)) :- closure(col_rate_of(R), _).
variant(col_rate_of(R), n, D) :- closure(col_rate_of(R), _), seg_nv(R, D).

closure(root_acc_of(R), root_acc) :- seg_parent(R, _), active(root_motion).
arg(root_acc_of(R), parent, root_acc(Rp)) :- closure(root_acc_of(R), _), seg_parent(R, Rp).
arg(root_acc_of(R), col, col(R)) :- closure(root_acc_of(R), _).
arg(root_acc_of(R), rate, col_rate(R)) :- closure(root_acc_of(R), _).
arg(root_acc_of(R), qd, qd(J)) :- closure(root_acc_of(R), _), seg_joint(R, J, _, _).
arg(root_acc_of(R), qdd, qdd(J)) :- closure(root_acc_of(R), _), seg_joint(R, J, _, _).
arg(root_acc_of(R), out, root_acc(R)) :- closure(root_acc_of(R), _).
variant(root_acc_of(R), n, D) :- closure(root_acc_of(R), _), seg_nv(R, D).

% after the segment's column (columns.lp: 7), before the frames' entries that read them (12)
site(root_twist_of(R), R, outward, 8) :- closure(root_twist_of(R), _).
site(col_rate_of(R), R, outward, 9) :- closure(col_rate_of(R), _).
site(root_acc_of(R), R, outward, 10) :- closure(root_acc_of(R), _).

role(root_twist, parent, in).        role(root_twist, col, in).       role(root_twist, qd, in).
role(root_twist, out, out).
role(column_rates, twist, in).       role(column_rates, col, in).     role(column_rates, out, out).
role(root_acc, parent, in).          role(root_acc, col, in).         role(root_acc, rate, in).
role(root_acc, qd, in).              role(root_acc, qdd, in).         role(root_acc, out, out).
