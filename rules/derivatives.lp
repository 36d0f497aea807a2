% derivatives.lp -- what the analytical derivatives of the dynamics share: the joint-space matrices, the
% support structure over the tree, the motion subspaces and the later sweeps. The RNEA's partial
% derivatives themselves are derived in root coordinates (derivatives_world.lp, Carpentier & Mansard,
% RSS 2018), for every kind of joint; M^-1 and the forward-dynamics derivatives in minverse.lp.
%
%   below(R, K):       moving segment R is K or in K's subtree (strictly_below: R != K)
%   dtau/dx(R, K):     nonzero only where R is at, above or below K (has_dwrench); the rest is zero
%   matrices:          nv x nv row-major, row = output DoF, column = input DoF: entry at(J_R, J_K) is
%                      the block of R's joint rows and K's joint columns (idx_v, Pinocchio's joint order)
% A joint of several DoF (a spherical joint, a free flyer) is in Pinocchio's tangent convention: q moves
% by q (+) dx, the joint's motion times exp(dx), so that every matrix is nv x nv, d/dq included.
% Sweeps after the solver's own three: d_outward, d_inward, d_final, d_product.

% joint_space_matrices: the solver builds nv x nv matrices (the derivatives, M^-1) over this support structure.
joint_space_matrices :- active(derivatives).
joint_space_matrices :- active(minverse).

% below(R, K): moving segment R is K or in K's subtree; strictly_below(R, K): R != K.
below(R, R) :- seg_parent(R, _), joint_space_matrices.
below(R, K) :- seg_parent(R, Rp), below(Rp, K).
strictly_below(R, K) :- below(R, K), R != K.

% subspace(R): the motion subspace column of a one-DoF joint (kind, axis, sign), a constant.
var(subspace(R), motion_subspace, 6) :- seg_parent(R, _), joint_space_matrices, not seg_free(R), not seg_spherical(R).
constant(subspace(R), joint_subspace(K, A, S)) :- seg_parent(R, _), joint_space_matrices, seg_variant(R, kind, K),
                                                  seg_variant(R, axis, A), seg_variant(R, sign, S).
% subspace_entry(R, I, S): R's subspace is S e_I, a principal axis (entries [angular; linear]: a revolute
% joint about x, y, z has I = 0, 1, 2, a prismatic one along them 3, 4, 5); a step reading it takes I and S
% as literals (variants e_index, e_sign: the derivative sweeps' _e kernels).
subspace_entry(R, I + O, S0 * S) :- constant(subspace(R), joint_subspace(K, principal(Ax, S0), S)),
                                    kind_offset(K, O), axis_index(Ax, I).
kind_offset(revolute, 0). kind_offset(prismatic, 3).
variant(C, e_index, I) :- closure(C, _), arg(C, subspace, subspace(R)), subspace_entry(R, I, _).
variant(C, e_sign, S) :- closure(C, _), arg(C, subspace, subspace(R)), subspace_entry(R, _, S).

% wrt(W, M, Q): derivatives w.r.t. W (q or qd) fill matrix M of quantity Q.
wrt(q, dtau_dq, torque_position_derivative).
wrt(qd, dtau_dqd, torque_velocity_derivative).
var(M, Q, N * N) :- wrt(_, M, Q), active(derivatives), nv(N).

% The entries of no related pair are zero: each matrix is cleared first when there are any.
has_dwrench(R, K) :- below(R, K), active(derivatives).
has_dwrench(R, K) :- strictly_below(K, R), active(derivatives).
unrelated(R, K) :- seg_parent(R, _), seg_parent(K, _), not has_dwrench(R, K), active(derivatives).
dzero_needed :- unrelated(_, _).
closure(dzero(M), zero_matrix) :- wrt(_, M, _), dzero_needed.
arg(dzero(M), out, M) :- closure(dzero(M), _).
variant(dzero(M), m, N) :- closure(dzero(M), _), nv(N).
site(dzero(M), R, d_outward, 0) :- closure(dzero(M), _), root(R), segment_ref(R).

% -- the later sweeps (schedule.lp sweep/3): d_outward, d_inward, d_final, then d_product at the root --
