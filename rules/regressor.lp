% regressor.lp -- the joint-torque regressor: tau = Y(q, qd, qdd) pi, linear in the inertial parameters.
%
%   pi_R      = [m, m c (3), I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]    segment R's ten parameters, about its
%               reference frame's origin, in its axes (Pinocchio's Inertia::toDynamicParameters)
%   A(R, R)   = A(twist(R), acc(R))      6 x 10: R's body wrench I a + v x* I v per unit of each entry
%                                        of pi_R (dyn2b/regressor.h)
%   A(R, Ap)  = X_A^* A(R, A)            R's ten columns carried inward, A a segment supporting R and
%                                        Ap its parent (a segment that moves)
%   Y(A, R)   = S_A^T A(R, A)            the rows of A's joint, R's block of ten columns, supports(R, A)
% The other blocks of Y are zero. Y is nv x 10 nb (nb the moving segments, one per joint), row-major;
% column block k belongs to the segment the k-th joint moves (Pinocchio's computeJointTorqueRegressor,
% nv x 10 (njoints - 1)). A joint of several DoF has that many rows: a spherical joint's the three
% torques of A(R, A)'s wrenches, a free flyer's (a floating base) their [force; torque]. Twists and
% accelerations are velocity.lp's and acceleration.lp's with the base acceleration (-gravity) at the
% root, so Y pi is RNEA's tau (force.lp) with pi the segments' inertias. Signs: S is the joint's own
% +axis times its sign.

needs_rel :- active(regressor).
active(support) :- active(regressor).

% regressor: Y. yreg(R, A): R's body regressor A(R, A), ten wrenches side by side, in A's frame.
regressor_bodies(B) :- active(regressor), B = #count{ R : seg_parent(R, _) }.
var(regressor, torque_regressor, 10 * N * B) :- active(regressor), nv(N), regressor_bodies(B).
var(yreg(R, A), body_regressor, 60) :- supports(R, A), active(regressor).

% The blocks of no supporting pair are zero: Y is cleared once.
closure(regressor_zero, zero_array) :- active(regressor).
arg(regressor_zero, out, regressor) :- closure(regressor_zero, _).
variant(regressor_zero, n, 10 * N * B) :- closure(regressor_zero, _), nv(N), regressor_bodies(B).

% A(R, R) = A(twist(R), acc(R))
closure(regressor_body(R), body_regressor) :- seg_parent(R, _), active(regressor).
arg(regressor_body(R), twist, twist(R)) :- closure(regressor_body(R), _).
arg(regressor_body(R), acc, acc(R)) :- closure(regressor_body(R), _).
arg(regressor_body(R), out, yreg(R, R)) :- closure(regressor_body(R), _).

% A(R, Ap) = X_A^* A(R, A)
closure(regressor_up(R, A), regressor_to_parent) :- supports(R, A), seg_parent(A, Ap), seg_parent(Ap, _),
                                                    active(regressor).
arg(regressor_up(R, A), rel, V) :- closure(regressor_up(R, A), _), rel_of(A, V).
arg(regressor_up(R, A), child, yreg(R, A)) :- closure(regressor_up(R, A), _).
arg(regressor_up(R, A), out, yreg(R, Ap)) :- closure(regressor_up(R, A), _), seg_parent(A, Ap).

% Y(A, R) = S_A^T A(R, A): ten entries from R's block in A's row
closure(regressor_row(R, A), regressor_row) :- supports(R, A), active(regressor).
arg(regressor_row(R, A), cols, yreg(R, A)) :- closure(regressor_row(R, A), _).
arg(regressor_row(R, A), out, elem(regressor, row_block(JA, JR, 10))) :- closure(regressor_row(R, A), _),
    seg_joint(A, JA, _, _), seg_joint(R, JR, _, _).
variant(regressor_row(R, A), V, X) :- closure(regressor_row(R, A), _), seg_variant(A, V, X).
variant(regressor_row(R, A), stride, 10 * B) :- closure(regressor_row(R, A), _), seg_nv(A, D), D > 1,
                                                regressor_bodies(B).     % a row's length

site(regressor_zero, R, outward, 0) :- closure(regressor_zero, _), root(R), segment_ref(R).
site(regressor_body(R), R, outward, 5) :- closure(regressor_body(R), _).
site(regressor_row(R, A), A, inward, 1) :- closure(regressor_row(R, A), _).
site(regressor_up(R, A), A, inward, 2) :- closure(regressor_up(R, A), _).

role(body_regressor, twist, in).     role(body_regressor, acc, in).   role(body_regressor, out, out).
role(regressor_to_parent, rel, in).  role(regressor_to_parent, child, in). role(regressor_to_parent, out, out).
role(regressor_row, cols, in).       role(regressor_row, out, out).

