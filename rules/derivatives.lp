% derivatives.lp -- analytical partial derivatives of inverse dynamics (RNEA), one column per degree
% of freedom (Carpentier & Mansard, RSS 2018; here in segment coordinates, Featherstone's notation).
%
% Column of x = q_k or qd_k, K the segment joint k moves, S = S(R) the motion subspace of R's joint.
% The joint transform turns with its own coordinate: d/dq_R (X(R) m) = (X(R) m) x S(R).
%   seed at K:               dv = v x S,  da = a x S              (x = q_k)
%                            dv = S,      da = v x S              (x = qd_k)
%   outward, R below K:      dv(R) = X dv(Rp);  da(R) = X da(Rp) + (dv(R) x S) qd_R
%   body, R at or below K:   dF(R) = I da + dv x* h + v x* I dv,  h = I v  (then children added)
%   inward, R below K:       dF(Rp) += X* dF(R)
%   inward from K:           dF(Rp)  = X* (dF(K) + S x* F(K))  (x = q_k);  X* dF(K)  (x = qd_k)
%   inward, above K:         dF(Rp)  = X* dF(R)                (one child of Rp leads to K)
%   torque:                  dtau_R / dx = S(R)^T dF(R);  zero where R is neither above nor below K
% v, a, F: twist, acceleration (-gravity at the root) and composite wrench of the segment: the RNEA's
% (wrench(R) after accumulation) or, for forward dynamics, recomputed from ABA's accelerations.
% The matrices are nv x nv row-major, row = output DoF, column = input DoF: entry at(J_R, J_K) is the
% block of R's joint rows and K's joint columns (idx_v, Pinocchio's joint order).
% Sweeps after the solver's own three: d_outward, d_inward, d_final, d_product.
%
% A free flyer (the floating base; S = identity for qd = [lin; ang], constant) is one column term K
% that stands for its six columns side by side (Pinocchio's tangent convention: q moves by q (+) dx, the
% base pose times exp(dx), so d/dx_c (X m) = (X m) x e_c as for a one-DoF joint). Its seeds need the
% parent's motion seen in K, vp = v - S qd and ap = a - S qdd - vp x S qd (S qd is not parallel to
% each e_c, as S qd_K is to S for one DoF):
%   free seed, column c:     dv_c = vp x e_c,  da_c = ap x e_c + dv_c x S qd   (x = q_c)
%                            dv_c = e_c,       da_c = vp x e_c                 (x = qd_c)
% then every column term below it is six entries wide (variant deriv: block), and its torque rows are
% S^T dF = [lin; ang] of dF (variant deriv: seed_free, row_free, block_free; stride nv along a column).
% A free flyer below a moving joint is refused (codegen/ir.py), as for the CRBA.

% -- the columns: one column term per moving segment (a free flyer's is six columns wide) -------------
% This column form is used with a free flyer; trees of one-DoF joints take the cheaper root-coordinate
% form of derivatives_world.lp (the same matrices; the seeds, zero entries and sweeps here are shared).
column_derivatives :- active(derivatives), not world_derivatives.
jacobian_active :- active(derivatives).
jacobian_active :- active(minverse).

% below(R, K): moving segment R is K or in K's subtree; strictly_below(R, K): R != K.
below(R, R) :- seg_parent(R, _), jacobian_active.
below(R, K) :- seg_parent(R, Rp), below(Rp, K).
strictly_below(R, K) :- below(R, K), R != K.

% dof_index(K, I): the index of one-DoF segment K among the segments, by (segment depth, joint) (M^-1's
% recursion, minverse.lp); dofs(N): nv, the matrices' size.
dof_before(K2, K) :- seg_joint(K2, J2, _, _), seg_joint(K, J, _, _), seg_depth(K2, D2), seg_depth(K, D),
                     D2 < D, jacobian_active.
dof_before(K2, K) :- seg_joint(K2, J2, _, _), seg_joint(K, J, _, _), seg_depth(K2, D), seg_depth(K, D),
                     J2 < J, jacobian_active.
dof_index(K, I) :- seg_joint(K, _, _, _), jacobian_active, I = #count{ K2 : dof_before(K2, K) }.
dofs(N) :- jacobian_active, nv(N).

% subspace(R): the motion subspace column of R's joint (kind, axis, sign), a constant.
var(subspace(R), motion_subspace, 6) :- seg_parent(R, _), jacobian_active, not seg_free(R).
constant(subspace(R), joint_subspace(K, A, S)) :- seg_parent(R, _), jacobian_active, seg_variant(R, kind, K),
                                                  seg_variant(R, axis, A), seg_variant(R, sign, S).

% wrt(W, M, Q): derivatives w.r.t. W (q or qd) fill matrix M of quantity Q.
wrt(q, dtau_dq, torque_position_derivative).
wrt(qd, dtau_dqd, torque_velocity_derivative).
var(M, Q, N * N) :- wrt(_, M, Q), active(derivatives), dofs(N).
% dv, da, dF of column term K: 6 x nv(K), its columns side by side.
var(dv(R, K, W), twist_derivative, 6 * D) :- below(R, K), seg_nv(K, D), wrt(W, _, _), column_derivatives.
var(da(R, K, W), acceleration_derivative, 6 * D) :- below(R, K), seg_nv(K, D), wrt(W, _, _), column_derivatives.
var(dwrench(R, K, W), wrench_derivative, 6 * D) :- below(R, K), seg_nv(K, D), wrt(W, _, _), column_derivatives.
var(dwrench(R, K, W), wrench_derivative, 6 * D) :- strictly_below(K, R), seg_nv(K, D), wrt(W, _, _),
                                                   column_derivatives.

% composite_wrench(R, V): the wrench the joint of R transmits, F(R).
composite_wrench(R, wrench(R)) :- seg_parent(R, _), active(derivatives), active(force).
composite_wrench(R, fd_wrench(R)) :- seg_parent(R, _), active(derivatives), not active(force).
var(fd_wrench(R), wrench, 6) :- composite_wrench(R, fd_wrench(R)).
closure(fd_body_wrench(R), body_wrench) :- composite_wrench(R, fd_wrench(R)).
arg(fd_body_wrench(R), inertia, inertia(R)) :- closure(fd_body_wrench(R), _).
arg(fd_body_wrench(R), twist, twist(R)) :- closure(fd_body_wrench(R), _).
arg(fd_body_wrench(R), acc, acc(R)) :- closure(fd_body_wrench(R), _).
arg(fd_body_wrench(R), out, fd_wrench(R)) :- closure(fd_body_wrench(R), _).
closure(fd_wrench_up(R), wrench_to_parent) :- composite_wrench(R, fd_wrench(R)), seg_parent(R, Rp), seg_parent(Rp, _).
arg(fd_wrench_up(R), rel, V) :- closure(fd_wrench_up(R), _), rel_of(R, V).
arg(fd_wrench_up(R), child, fd_wrench(R)) :- closure(fd_wrench_up(R), _).
arg(fd_wrench_up(R), parent, fd_wrench(Rp)) :- closure(fd_wrench_up(R), _), seg_parent(R, Rp).

% -- outward: seeds and propagation -------------------------------------------------------------------
% momentum(R) = I v, shared by every column's body term.
var(momentum(R), wrench, 6) :- seg_parent(R, _), column_derivatives.
closure(dmomentum(R), momentum) :- seg_parent(R, _), column_derivatives.
arg(dmomentum(R), inertia, inertia(R)) :- closure(dmomentum(R), _).
arg(dmomentum(R), twist, twist(R)) :- closure(dmomentum(R), _).
arg(dmomentum(R), out, momentum(R)) :- closure(dmomentum(R), _).
closure(dseed(K, q), dseed_position) :- below(K, K), column_derivatives.
closure(dseed(K, qd), dseed_velocity) :- below(K, K), column_derivatives.
arg(dseed(K, W), subspace, subspace(K)) :- closure(dseed(K, W), _), not seg_free(K).
arg(dseed(K, W), twist, twist(K)) :- closure(dseed(K, W), _).
arg(dseed(K, q), acc, acc(K)) :- closure(dseed(K, q), _).
arg(dseed(K, W), inertia, inertia(K)) :- closure(dseed(K, W), _).
arg(dseed(K, W), momentum, momentum(K)) :- closure(dseed(K, W), _).
arg(dseed(K, W), dv, dv(K, K, W)) :- closure(dseed(K, W), _).
arg(dseed(K, W), da, da(K, K, W)) :- closure(dseed(K, W), _).
arg(dseed(K, W), out, dwrench(K, K, W)) :- closure(dseed(K, W), _).
arg(dseed(K, W), qd, qd(J)) :- closure(dseed(K, W), _), seg_free(K), seg_joint(K, J, _, _).
arg(dseed(K, q), qdd, qdd(J)) :- closure(dseed(K, q), _), seg_free(K), seg_joint(K, J, _, _).

closure(doutward(R, K, W), derivative_outward) :- strictly_below(R, K), wrt(W, _, _), column_derivatives.
arg(doutward(R, K, W), rel, V) :- closure(doutward(R, K, W), _), rel_of(R, V).
arg(doutward(R, K, W), subspace, subspace(R)) :- closure(doutward(R, K, W), _).
arg(doutward(R, K, W), qd, qd(J)) :- closure(doutward(R, K, W), _), seg_joint(R, J, _, _).
arg(doutward(R, K, W), twist, twist(R)) :- closure(doutward(R, K, W), _).
arg(doutward(R, K, W), inertia, inertia(R)) :- closure(doutward(R, K, W), _).
arg(doutward(R, K, W), momentum, momentum(R)) :- closure(doutward(R, K, W), _).
arg(doutward(R, K, W), parent_dv, dv(Rp, K, W)) :- closure(doutward(R, K, W), _), seg_parent(R, Rp).
arg(doutward(R, K, W), parent_da, da(Rp, K, W)) :- closure(doutward(R, K, W), _), seg_parent(R, Rp).
arg(doutward(R, K, W), dv, dv(R, K, W)) :- closure(doutward(R, K, W), _).
arg(doutward(R, K, W), da, da(R, K, W)) :- closure(doutward(R, K, W), _).
arg(doutward(R, K, W), out, dwrench(R, K, W)) :- closure(doutward(R, K, W), _).

% -- inward: composite wrench derivatives and the torque rows ---------------------------------------
% dwrench_up(R, K, W): R's column entry moves into its parent (which moves).
closure(dwrench_up(R, K, W), wrench_to_parent_add) :- strictly_below(R, K), wrt(W, _, _), column_derivatives.
closure(dwrench_up(R, R, q), derivative_seed_to_parent) :- below(R, R), seg_parent(R, Rp), seg_parent(Rp, _),
                                                          column_derivatives.
closure(dwrench_up(R, R, qd), wrench_to_parent_write) :- below(R, R), seg_parent(R, Rp), seg_parent(Rp, _),
                                                        column_derivatives.
closure(dwrench_up(R, K, W), wrench_to_parent_write) :- strictly_below(K, R), seg_parent(R, Rp), seg_parent(Rp, _),
                                                       wrt(W, _, _), column_derivatives.
arg(dwrench_up(R, K, W), rel, V) :- closure(dwrench_up(R, K, W), _), rel_of(R, V).
arg(dwrench_up(R, K, W), child, dwrench(R, K, W)) :- closure(dwrench_up(R, K, W), _).
arg(dwrench_up(R, K, W), parent, dwrench(Rp, K, W)) :- closure(dwrench_up(R, K, W), _), seg_parent(R, Rp).
arg(dwrench_up(R, R, q), subspace, subspace(R)) :- closure(dwrench_up(R, R, q), derivative_seed_to_parent).
arg(dwrench_up(R, R, q), wrench, V) :- closure(dwrench_up(R, R, q), derivative_seed_to_parent),
                                       composite_wrench(R, V).

% dtorque(R, K, W): row R, column K of dtau/dW; zero_matrix first where some entry is structurally zero.
has_dwrench(R, K) :- below(R, K), active(derivatives).
has_dwrench(R, K) :- strictly_below(K, R), active(derivatives).
closure(dtorque(R, K, W), joint_torque_generic) :- has_dwrench(R, K), wrt(W, _, _), column_derivatives.
arg(dtorque(R, K, W), subspace, subspace(R)) :- closure(dtorque(R, K, W), _), not seg_free(R).
arg(dtorque(R, K, W), wrench, dwrench(R, K, W)) :- closure(dtorque(R, K, W), _).
arg(dtorque(R, K, W), out, elem(M, at(JR, JK))) :- closure(dtorque(R, K, W), _), wrt(W, M, _),
                                                    seg_joint(R, JR, _, _), seg_joint(K, JK, _, _).
unrelated(R, K) :- seg_parent(R, _), seg_parent(K, _), not has_dwrench(R, K), active(derivatives).
dzero_needed :- unrelated(_, _).
closure(dzero(M), zero_matrix) :- wrt(_, M, _), dzero_needed.
arg(dzero(M), out, M) :- closure(dzero(M), _).
variant(dzero(M), m, N) :- closure(dzero(M), _), dofs(N).

% A free flyer's closures: its seeds and 6 x 6 torque block, its torque row entries of the columns below
% it (down its six rows: stride nv), and the six-wide column terms below it.
variant(dseed(K, W), deriv, seed_free) :- closure(dseed(K, W), _), seg_free(K).
variant(dtorque(K, K, W), deriv, block_free) :- closure(dtorque(K, K, W), _), seg_free(K).
variant(dtorque(R, K, W), deriv, row_free) :- closure(dtorque(R, K, W), _), seg_free(R), R != K.
variant(dtorque(R, K, W), deriv, block) :- closure(dtorque(R, K, W), _), seg_free(K), R != K.
variant(doutward(R, K, W), deriv, block) :- closure(doutward(R, K, W), _), seg_free(K).
variant(dwrench_up(R, K, W), deriv, block) :- closure(dwrench_up(R, K, W), _), seg_free(K).
variant(dtorque(R, K, W), stride, N) :- closure(dtorque(R, K, W), _), seg_free(R), nv(N).

site(dzero(M), R, d_outward, 0) :- closure(dzero(M), _), root(R), segment_ref(R).
site(fd_body_wrench(R), R, d_outward, 1) :- closure(fd_body_wrench(R), _).
site(dmomentum(R), R, d_outward, 1) :- closure(dmomentum(R), _).
site(dseed(K, W), K, d_outward, 2) :- closure(dseed(K, W), _).
site(doutward(R, K, W), R, d_outward, 2) :- closure(doutward(R, K, W), _).
site(dtorque(R, K, W), R, d_inward, 1) :- closure(dtorque(R, K, W), _).
site(dwrench_up(R, K, W), R, d_inward, 2) :- closure(dwrench_up(R, K, W), _).
site(fd_wrench_up(R), R, d_inward, 3) :- closure(fd_wrench_up(R), _).

% -- the later sweeps: outward, inward, outward, then products at the root ----------------------------
sweep_rank(d_outward, 4).
sweep_rank(d_inward, 5).
sweep_rank(d_final, 6).
sweep_rank(d_product, 7).
order(C, S, D, K) :- needed_closure(C), site(C, R, d_outward, K), sweep_rank(d_outward, S), seg_depth(R, D).
order(C, S, M - D, K) :- needed_closure(C), site(C, R, d_inward, K), sweep_rank(d_inward, S),
                         seg_depth(R, D), max_seg_depth(M).
order(C, S, D, K) :- needed_closure(C), site(C, R, d_final, K), sweep_rank(d_final, S), seg_depth(R, D).
order(C, S, D, K) :- needed_closure(C), site(C, R, d_product, K), sweep_rank(d_product, S), seg_depth(R, D).

% -- operators ----------------------------------------------------------------------------------------
role(dseed_position, subspace, in).  role(dseed_position, twist, in).  role(dseed_position, acc, in).
role(dseed_position, inertia, in).   role(dseed_position, dv, out).    role(dseed_position, da, out).
role(dseed_position, out, out).       role(dseed_position, momentum, in).
role(dseed_position, qd, in).        role(dseed_position, qdd, in).   role(dseed_velocity, qd, in).
role(momentum, inertia, in).         role(momentum, twist, in).        role(momentum, out, out).
role(dseed_velocity, momentum, in).  role(derivative_outward, momentum, in).
role(dseed_velocity, subspace, in).  role(dseed_velocity, twist, in).  role(dseed_velocity, inertia, in).
role(dseed_velocity, dv, out).       role(dseed_velocity, da, out).    role(dseed_velocity, out, out).
role(derivative_outward, rel, in).   role(derivative_outward, subspace, in). role(derivative_outward, qd, in).
role(derivative_outward, twist, in). role(derivative_outward, inertia, in).
role(derivative_outward, parent_dv, in). role(derivative_outward, parent_da, in).
role(derivative_outward, dv, out).   role(derivative_outward, da, out). role(derivative_outward, out, out).
role(derivative_seed_to_parent, rel, in). role(derivative_seed_to_parent, subspace, in).
role(derivative_seed_to_parent, wrench, in). role(derivative_seed_to_parent, child, in).
role(derivative_seed_to_parent, parent, out).
role(wrench_to_parent_write, rel, in). role(wrench_to_parent_write, child, in).
role(wrench_to_parent_write, parent, out).
role(wrench_to_parent_add, rel, in). role(wrench_to_parent_add, child, in).
role(wrench_to_parent_add, parent, acc).
role(joint_torque_generic, subspace, in). role(joint_torque_generic, wrench, in).
role(joint_torque_generic, out, out).
role(zero_matrix, out, out).
