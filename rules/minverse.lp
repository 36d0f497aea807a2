% minverse.lp -- the inverse joint-space inertia matrix M^-1 by the articulated-body recursion
% (Carpentier, "Analytical inverse of the joint space inertia matrix", 2018; Featherstone's ABA).
%
% Without velocity and gravity the ABA is linear in tau: qdd = M^-1 tau. Run on the unit torques e_k of
% all columns at once, its bias force becomes a 6 x n matrix F(R, .) (column k non-zero for K at or
% below R) and qdd_R a row of M^-1:
%   d_outward:  IA(R) = I(R)
%   d_inward:   U = IA S;  Dinv = 1 / (S^T U);  mu(R, K) = Dinv (delta_RK - S^T F(R, K))   K at/below R
%               IA(Rp) += X* (IA - U Dinv U^T) X^-1;  F(Rp, K) = X* (F(R, K) + U mu(R, K))  (F(R, R) = 0)
%   d_final:    ap = X a(Rp, K) (zero below the fixed root);  Minv(R, K) = mu(R, K) - Dinv U^T ap
%               a(R, K) = ap + S Minv(R, K)       K in R's top branch, not strictly above R
%               Minv(R, K) = Minv(K, R) for K strictly above R (symmetry); zero across top branches.
% (mu(R, K) = 0 for K outside R's subtree; the sweeps are derivatives.lp's.)
%
% A free flyer's D = S^T IA S is a 6 x 6 block, a spherical joint's a 3 x 3 one, not the scalar of this
% recursion: with one (a floating base, a ball joint), M^-1 is instead the inverse of the CRBA's M
% (composite.lp) by a dense Cholesky factorisation,
%   M = L L^T,  M^-1 = L^-T L^-1                                  (O(nv^3), in d_final)

needs_rel :- active(minverse).
% minv_dense: M^-1 from M (a free flyer or a spherical joint is present); minv_recursive: by the
% recursion below.
minv_dense :- active(minverse), seg_free(_).
minv_dense :- active(minverse), seg_spherical(_).
minv_recursive :- active(minverse), not minv_dense.
% With the ABA in the same solver (aba_derivatives) its articulated inertias are the recursion's (IA does
% not depend on qd or tau; the ABA reduces into the parent without changing IA(R)): minv_ia(R, V).
minv_shares_ia :- minv_recursive, active(articulated), not aba_split.
minv_ia(R, ia(R)) :- seg_parent(R, _), minv_shares_ia.
minv_ia(R, mia(R)) :- seg_parent(R, _), minv_recursive, not minv_shares_ia.

% top(R, T): T is the segment below the root whose subtree holds R.
top(R, R) :- seg_parent(R, Rp), root(Rp), minv_recursive.
top(R, T) :- seg_parent(R, Rp), top(Rp, T).
% minv_col(R, K): entry (R, K) is computed by the recursion (the rest mirrored or zero).
minv_col(R, K) :- top(R, T), top(K, T), not strictly_below(R, K).

var(minv, inverse_inertia, N * N) :- active(minverse), nv(N).
var(mia(R), articulated_inertia, 36) :- seg_parent(R, _), minv_recursive, not minv_shares_ia.
var(mu_vec(R), wrench, 6) :- seg_parent(R, _), minv_recursive.
var(mdinv(R), scalar, 1) :- seg_parent(R, _), minv_recursive.
var(mforce(R, K), wrench, 6) :- strictly_below(K, R), minv_recursive.
var(mu(R, K), scalar, 1) :- below(K, R), minv_recursive.
var(macc(R, K), acceleration, 6) :- minv_col(R, K).

closure(minv_init(R), minv_init) :- seg_parent(R, _), minv_recursive, not minv_shares_ia.
arg(minv_init(R), inertia, inertia(R)) :- closure(minv_init(R), _).
arg(minv_init(R), ia, mia(R)) :- closure(minv_init(R), _).

closure(minv_project(R), minv_project) :- seg_parent(R, _), minv_recursive.
arg(minv_project(R), ia, V) :- closure(minv_project(R), _), minv_ia(R, V).
arg(minv_project(R), subspace, subspace(R)) :- closure(minv_project(R), _).
arg(minv_project(R), u_vec, mu_vec(R)) :- closure(minv_project(R), _).
arg(minv_project(R), dinv, mdinv(R)) :- closure(minv_project(R), _).

closure(minv_unit(R), copy_scalar) :- seg_parent(R, _), minv_recursive.
arg(minv_unit(R), in, mdinv(R)) :- closure(minv_unit(R), _).
arg(minv_unit(R), out, mu(R, R)) :- closure(minv_unit(R), _).

closure(minv_u(R, K), minv_u) :- strictly_below(K, R), minv_recursive.
arg(minv_u(R, K), subspace, subspace(R)) :- closure(minv_u(R, K), _).
arg(minv_u(R, K), dinv, mdinv(R)) :- closure(minv_u(R, K), _).
arg(minv_u(R, K), force, mforce(R, K)) :- closure(minv_u(R, K), _).
arg(minv_u(R, K), out, mu(R, K)) :- closure(minv_u(R, K), _).

closure(minv_reduce(R), minv_reduce) :- seg_parent(R, Rp), seg_parent(Rp, _), minv_recursive,
                                       not minv_shares_ia.
arg(minv_reduce(R), rel, V) :- closure(minv_reduce(R), _), rel_of(R, V).
arg(minv_reduce(R), ia, mia(R)) :- closure(minv_reduce(R), _).
arg(minv_reduce(R), u_vec, mu_vec(R)) :- closure(minv_reduce(R), _).
arg(minv_reduce(R), dinv, mdinv(R)) :- closure(minv_reduce(R), _).
arg(minv_reduce(R), parent_ia, mia(Rp)) :- closure(minv_reduce(R), _), seg_parent(R, Rp).

closure(minv_up(R, R), minv_up_unit) :- seg_parent(R, Rp), seg_parent(Rp, _), minv_recursive.
closure(minv_up(R, K), minv_up) :- strictly_below(K, R), seg_parent(R, Rp), seg_parent(Rp, _), minv_recursive.
arg(minv_up(R, K), rel, V) :- closure(minv_up(R, K), _), rel_of(R, V).
arg(minv_up(R, K), force, mforce(R, K)) :- closure(minv_up(R, K), minv_up).
arg(minv_up(R, K), u_vec, mu_vec(R)) :- closure(minv_up(R, K), _).
arg(minv_up(R, K), mu, mu(R, K)) :- closure(minv_up(R, K), _).
arg(minv_up(R, K), out, mforce(Rp, K)) :- closure(minv_up(R, K), _), seg_parent(R, Rp).

% minv_row(R, K): at a top segment from rest; below, with the parent's column acceleration and mu (zero
% for K outside R's subtree).
closure(minv_row(R, K), minv_row_top) :- minv_col(R, K), top(R, R).
closure(minv_row(R, K), minv_row) :- minv_col(R, K), not top(R, R), below(K, R).
closure(minv_row(R, K), minv_row_cross) :- minv_col(R, K), not top(R, R), not below(K, R).
arg(minv_row(R, K), rel, V) :- closure(minv_row(R, K), Op), Op != minv_row_top, rel_of(R, V).
arg(minv_row(R, K), parent, macc(Rp, K)) :- closure(minv_row(R, K), Op), Op != minv_row_top, seg_parent(R, Rp).
arg(minv_row(R, K), subspace, subspace(R)) :- closure(minv_row(R, K), _).
arg(minv_row(R, K), u_vec, mu_vec(R)) :- closure(minv_row(R, K), Op), Op != minv_row_top.
arg(minv_row(R, K), dinv, mdinv(R)) :- closure(minv_row(R, K), Op), Op != minv_row_top.
arg(minv_row(R, K), mu, mu(R, K)) :- closure(minv_row(R, K), Op), Op != minv_row_cross.
arg(minv_row(R, K), acc, macc(R, K)) :- closure(minv_row(R, K), _).
arg(minv_row(R, K), out, elem(minv, at(JR, JK))) :- closure(minv_row(R, K), _), seg_joint(R, JR, _, _),
                                                    seg_joint(K, JK, _, _).

closure(minv_mirror(R, K), copy_scalar) :- strictly_below(R, K), minv_recursive.
arg(minv_mirror(R, K), in, elem(minv, at(JK, JR))) :- closure(minv_mirror(R, K), _), seg_joint(R, JR, _, _),
                                                     seg_joint(K, JK, _, _).
arg(minv_mirror(R, K), out, elem(minv, at(JR, JK))) :- closure(minv_mirror(R, K), _), seg_joint(R, JR, _, _),
                                                      seg_joint(K, JK, _, _).

minv_some_zero :- top(_, T1), top(_, T2), T1 != T2.
closure(minv_zero, zero_matrix) :- minv_recursive, minv_some_zero.
arg(minv_zero, out, minv) :- closure(minv_zero, _).
variant(minv_zero, m, N) :- closure(minv_zero, _), nv(N).

site(minv_zero, R, d_outward, 0) :- closure(minv_zero, _), root(R), segment_ref(R).
site(minv_init(R), R, d_outward, 3) :- closure(minv_init(R), _).
site(minv_project(R), R, d_inward, 4) :- closure(minv_project(R), _).
site(minv_unit(R), R, d_inward, 5) :- closure(minv_unit(R), _).
site(minv_u(R, K), R, d_inward, 5) :- closure(minv_u(R, K), _).
site(minv_reduce(R), R, d_inward, 6) :- closure(minv_reduce(R), _).
site(minv_up(R, K), R, d_inward, 6) :- closure(minv_up(R, K), _).
site(minv_row(R, K), R, d_final, 1) :- closure(minv_row(R, K), _).
site(minv_mirror(R, K), R, d_final, 9) :- closure(minv_mirror(R, K), _).

% -- M^-1 with a free flyer: the dense inverse of M ---------------------------------------------------
active(composite) :- minv_dense.
var(minv_factor, cholesky_factor, N * N) :- minv_dense, nv(N).
closure(minv_inverse, spd_inverse) :- minv_dense.
arg(minv_inverse, in, mass_matrix) :- closure(minv_inverse, _).
arg(minv_inverse, work, minv_factor) :- closure(minv_inverse, _).
arg(minv_inverse, out, minv) :- closure(minv_inverse, _).
variant(minv_inverse, m, N) :- closure(minv_inverse, _), nv(N).
site(minv_inverse, R, d_final, 0) :- closure(minv_inverse, _), root(R), segment_ref(R).

% -- forward dynamics derivatives: dqdd/dx = -M^-1 dtau/dx at qdd = ABA(q, qd, tau) (dqdd/dtau = M^-1)
fd_wrt(q, dtau_dq, dqdd_dq, acceleration_position_derivative).
fd_wrt(qd, dtau_dqd, dqdd_dqd, acceleration_velocity_derivative).
var(D, Q, N * N) :- fd_wrt(_, _, D, Q), active(derivatives), active(minverse), nv(N).
closure(fd_derivative(W), mat_neg_mul) :- fd_wrt(W, _, _, _), active(derivatives), active(minverse).
arg(fd_derivative(W), a, minv) :- closure(fd_derivative(W), _).
arg(fd_derivative(W), b, T) :- closure(fd_derivative(W), _), fd_wrt(W, T, _, _).
arg(fd_derivative(W), out, D) :- closure(fd_derivative(W), _), fd_wrt(W, _, D, _).
variant(fd_derivative(W), m, N) :- closure(fd_derivative(W), _), nv(N).
site(fd_derivative(W), R, d_product, 1) :- closure(fd_derivative(W), _), root(R), segment_ref(R).
