% policy_closed_chain.lp -- closed_chain: hybrid | kkt: how forward dynamics solves a system's grasps.
%
%   hybrid (default): the hybrid-dynamics sweeps (Vereshchagin; drivers.lp, grasp_blocks.lp): the grasps'
%       constraint forces propagate inward with the articulated inertias, their m x m system is formed
%       from the sweeps, solved, and one final sweep gives qdd. Linear in the joints (O(n m + m^2 n_c)),
%       no joint-space matrix: the fast choice, and the default.
%   kkt: the constrained dynamics as a Schur complement of the KKT system
%       [M  -Jc^T; Jc  0] [qdd; lambda] = [tau - h; gamma]:
%       qdd0 = ABA(q, qd, tau) (unconstrained), M^-1 (minverse.lp; the inverse of the CRBA's M by a dense
%       Cholesky factorisation when a free flyer carries the object), Jc the grasps' rows (each row d's
%       wrench in root coordinates, X*_{root<-O} d, against the columns of the joints supporting O, minus
%       those supporting W), r = gamma - Jc qdd0 (the drift less the rows' acceleration in the
%       unconstrained motion, from ABA's accelerations), then
%           lambda = (Jc M^-1 Jc^T)^-1 r,    qdd = qdd0 + M^-1 Jc^T lambda.
%       O(nv^2) to O(nv^3) and an nv x nv matrix: slower, a second formulation of the same dynamics
%       (lambda is hybrid's nu: the grasp wrenches are the same), for grasps only (no joint loop).

policy_default(closed_chain, hybrid).
policy_value(closed_chain, hybrid).
policy_value(closed_chain, kkt).

% kkt_dynamics: forward dynamics of a system with grasps, by the KKT system's Schur complement.
kkt_dynamics :- policy(closed_chain, kkt), solver(_, aba), cut(G, _, _), grasp(G, _, _, _).
error(kkt_joint_loop, J, none) :- kkt_dynamics, cut(J, _, _), joint(J).

active(minverse) :- kkt_dynamics.
active(columns) :- kkt_dynamics.

% kkt_row(K, G, Dir), kkt_index(K, X), kkt_rows(M): grasp G's rows, row X of M.
kkt_row(lc(G, Dir), G, Dir) :- kkt_dynamics, cut(G, _, _), grasp(G, Kind, _, _), grasp_constrains(Kind, Dir).
kkt_index(K, X) :- kkt_row(K, _, _), X = #count{ K2 : kkt_row(K2, _, _), K2 < K }.
kkt_rows(M) :- kkt_dynamics, M = #count{ K : kkt_row(K, _, _) }.
kkt_block(G, X0, N) :- kkt_row(_, G, _), X0 = #min{ X : kkt_row(K, G, _), kkt_index(K, X) },
                       N = #count{ K : kkt_row(K, G, _) }.
grasp_row_force(G, Dir, kkt_lambda, X) :- kkt_row(K, G, Dir), kkt_index(K, X).

% kkt_support(F, A): the joint moving A supports frame F; kkt_column(G, A, S): A's column enters G's
% rows with sign S (+1 it moves the object's frame, -1 the end effector's, not both).
kkt_support(F, R) :- kkt_row(_, G, _), cut(G, F, _), seg(F, R), seg_parent(R, _).
kkt_support(F, R) :- kkt_row(_, G, _), cut(G, _, F), seg(F, R), seg_parent(R, _).
kkt_support(F, Ap) :- kkt_support(F, A), seg_parent(A, Ap), seg_parent(Ap, _).
kkt_column(G, A, 1) :- kkt_block(G, _, _), cut(G, O, W), kkt_support(O, A), not kkt_support(W, A).
kkt_column(G, A, -1) :- kkt_block(G, _, _), cut(G, O, W), kkt_support(W, A), not kkt_support(O, A).

var(kkt_local(G), wrench_list, 6 * N) :- kkt_block(G, _, N).
constant(kkt_local(G), grasp_unit_directions(G)) :- kkt_block(G, _, _).
var(kkt_dirs(G), wrench_list, 6 * N) :- kkt_block(G, _, N).
var(kkt_jac, constraint_jacobian, M * N) :- kkt_rows(M), nv(N).
var(kkt_rhs, acceleration_energy, M) :- kkt_rows(M).
var(kkt_lambda, constraint_force, M) :- kkt_rows(M).
var(kkt_dq, joint_acceleration_correction, N) :- kkt_dynamics, nv(N).

role(kkt_directions, dir, in). role(kkt_directions, pose_of, in). role(kkt_directions, out, out).
role(kkt_entry, dir, in). role(kkt_entry, col, in). role(kkt_entry, out, acc).
role(kkt_residual, dir, in). role(kkt_residual, pose_of, in). role(kkt_residual, pose_wrt, in).
role(kkt_residual, pose_seg_of, in). role(kkt_residual, pose_seg_wrt, in). role(kkt_residual, acc_of, in).
role(kkt_residual, acc_wrt, in). role(kkt_residual, twist_of, in). role(kkt_residual, twist_wrt, in).
role(kkt_residual, out, out).
role(kkt_solve, jac, in). role(kkt_solve, minv, in). role(kkt_solve, rhs, in).
role(kkt_solve, lambda, out). role(kkt_solve, dq, out).
role(kkt_correct, in, in). role(kkt_correct, out, acc).

% Jc: cleared, then each grasp's rows against each supporting joint's columns (columns.lp col(A)).
closure(kkt_zero, zero_array) :- kkt_dynamics.
arg(kkt_zero, out, kkt_jac) :- closure(kkt_zero, _).
variant(kkt_zero, n, M * N) :- closure(kkt_zero, _), kkt_rows(M), nv(N).

closure(kkt_directions(G), kkt_directions) :- kkt_block(G, _, _).
arg(kkt_directions(G), dir, kkt_local(G)) :- closure(kkt_directions(G), _).
arg(kkt_directions(G), pose_of, pose(O)) :- closure(kkt_directions(G), _), cut(G, O, _).
arg(kkt_directions(G), out, kkt_dirs(G)) :- closure(kkt_directions(G), _).
variant(kkt_directions(G), n, N) :- closure(kkt_directions(G), _), kkt_block(G, _, N).

closure(kkt_entry(G, A), kkt_entry) :- kkt_column(G, A, _).
arg(kkt_entry(G, A), dir, kkt_dirs(G)) :- closure(kkt_entry(G, A), _).
arg(kkt_entry(G, A), col, col(A)) :- closure(kkt_entry(G, A), _).
arg(kkt_entry(G, A), out, elem(kkt_jac, col(J))) :- closure(kkt_entry(G, A), _), seg_joint(A, J, _, _).
variant(kkt_entry(G, A), n, N) :- closure(kkt_entry(G, A), _), kkt_block(G, _, N).
variant(kkt_entry(G, A), x, X) :- closure(kkt_entry(G, A), _), kkt_block(G, X, _).
variant(kkt_entry(G, A), sign, S) :- kkt_column(G, A, S).
variant(kkt_entry(G, A), columns, D) :- closure(kkt_entry(G, A), _), seg_nv(A, D).
variant(kkt_entry(G, A), stride, N) :- closure(kkt_entry(G, A), _), nv(N).

% r = gamma - Jc qdd0 per row, from ABA's accelerations of the two frames' segments.
closure(kkt_residual(G), kkt_residual) :- kkt_block(G, _, _).
arg(kkt_residual(G), dir, kkt_local(G)) :- closure(kkt_residual(G), _).
arg(kkt_residual(G), pose_of, pose(O)) :- closure(kkt_residual(G), _), cut(G, O, _).
arg(kkt_residual(G), pose_wrt, pose(W)) :- closure(kkt_residual(G), _), cut(G, _, W).
arg(kkt_residual(G), pose_seg_of, pose(Ro)) :- closure(kkt_residual(G), _), cut(G, O, _), seg(O, Ro).
arg(kkt_residual(G), pose_seg_wrt, pose(Rw)) :- closure(kkt_residual(G), _), cut(G, _, W), seg(W, Rw).
arg(kkt_residual(G), acc_of, acc(Ro)) :- closure(kkt_residual(G), _), cut(G, O, _), seg(O, Ro).
arg(kkt_residual(G), acc_wrt, acc(Rw)) :- closure(kkt_residual(G), _), cut(G, _, W), seg(W, Rw).
arg(kkt_residual(G), twist_of, V) :- closure(kkt_residual(G), _), cut_twist(G, of, V).
arg(kkt_residual(G), twist_wrt, V) :- closure(kkt_residual(G), _), cut_twist(G, wrt, V).
arg(kkt_residual(G), out, elem(kkt_rhs, X)) :- closure(kkt_residual(G), _), kkt_block(G, X, _).
variant(kkt_residual(G), n, N) :- closure(kkt_residual(G), _), kkt_block(G, _, N).

closure(kkt_solve, kkt_solve) :- kkt_dynamics.
arg(kkt_solve, jac, kkt_jac) :- closure(kkt_solve, _).
arg(kkt_solve, minv, minv) :- closure(kkt_solve, _).
arg(kkt_solve, rhs, kkt_rhs) :- closure(kkt_solve, _).
arg(kkt_solve, lambda, kkt_lambda) :- closure(kkt_solve, _).
arg(kkt_solve, dq, kkt_dq) :- closure(kkt_solve, _).
variant(kkt_solve, m, M) :- closure(kkt_solve, _), kkt_rows(M).
variant(kkt_solve, n, N) :- closure(kkt_solve, _), nv(N).

% qdd = qdd0 + M^-1 Jc^T lambda, joint by joint.
closure(kkt_correct(J), kkt_correct) :- kkt_dynamics, tree_joint(J), not follower(J).
arg(kkt_correct(J), in, elem(kkt_dq, col(J))) :- closure(kkt_correct(J), _).
arg(kkt_correct(J), out, qdd(J)) :- closure(kkt_correct(J), _).
variant(kkt_correct(J), n, D) :- closure(kkt_correct(J), _), joint_dof(J, _, D).

% After ABA (final) and M^-1 (minverse.lp's d_ sweeps): a sweep of its own.
sweep_rank(kkt, 8).
order(C, S, D, K) :- needed_closure(C), site(C, R, kkt, K), sweep_rank(kkt, S), seg_depth(R, D).
site(kkt_zero, R, outward, 0) :- closure(kkt_zero, _), root_site(R).
site(kkt_directions(G), R, outward, 12) :- closure(kkt_directions(G), _), loop_site(G, R).
site(kkt_entry(G, A), R, outward, 12) :- closure(kkt_entry(G, A), _), loop_site(G, R).
site(kkt_residual(G), R, kkt, 1) :- closure(kkt_residual(G), _), root_site(R).
site(kkt_solve, R, kkt, 2) :- closure(kkt_solve, _), root_site(R).
site(kkt_correct(J), R, kkt, 3) :- closure(kkt_correct(J), _), root_site(R).
