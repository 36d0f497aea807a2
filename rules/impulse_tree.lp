% impulse_tree.lp -- impulse.lp's steps along the DoF tree as straight-line statements: the loops of
% dyn2b/contact.h over the tree unrolled at synthesis, every entry a constant index, none off the tree's
% pattern touched. The tree is known when the solver is written; at run time the kernels walk it through
% the parent array, one dependent load per step, which at Solo-12's sizes cost more than the products it
% saves (bench/run.py solo12-ff-impulse). Above 128 DoF calls.lp calls the kernels instead (unrolled_tree).
%
%   M = L^T L (ltl_factor), for k = n-1 .. 0:    d_k = 1 / sqrt(L_kk);  L_ki *= d_k;  L_ij -= L_ki L_kj;
%                                                L_kk = d_k       (i an ancestor of k, j of i or i itself)
%   Y = L^-T J^T (contact_rows), per row r, down the chain from the root:  Y_ri = (J_ri - sum_d L_di Y_rd) L_ii
%   K = Y1 Y2^T (contact_block):                 K_ij = sum over the DoFs both chains share of Y1_ic Y2_jc
%   b = -(1 + r) J v (contact_velocity):         b_i = s (sum over the chain of J_id v_d), s = -(1 + r)
%   z += Y^T lambda (contact_back):              z_d += sum_i Y_id lambda_i, d on the chain
%   x = v + L^-1 z (contact_after), up the DoFs: x_i = (z_i - sum_j L_ij x_j) L_ii, then x_i += v_i
% (L's diagonal holds 1 / L_ii; d below the chain's i, j above i; s and NaN for r outside [0, 1] from
% dyn2b_restitution_factor and dyn2b_restitution_check).
%
%   dof_parent(D, P):      velocity DoF D's parent in the DoF tree is P (-1: none): a joint's DoFs in a
%                          row, its first after its parent joint's last (the constant dof_tree).
%   on_chain(D, A):        DoF A is D or an ancestor of D.
%   tree_row(C, R), tree_col(C, K): row R (column K) of closure C's contact rows (block), from 0.
%   tree_stmt(C, Key, S):  closure C (printed by template tree_statements) has the statement S; its
%                          statements print in the order of their integer tuples Key.
%   tree_term(C, Key, P, T): the sum in C's statement Key has the product T as its term at position P
%                          (the terms print in the order of P).
%
% Statements, on entries e(Role, I) (entry I of the closure's argument Role) and d_K (1 / sqrt(L_KK)):
%   set(A, B): A = B.   rsqrt(K, A): d_K = 1 / sqrt(A).   scale(A, K): A *= d_K.   sub(A, B, C): A -= B C.
%   set_d(A, K): A = d_K.   solve(A, B, G): A = (B - sum) G.   dot(A): A = sum.   scaled_dot(A): A = s sum.
%   add_dot(A): A += sum.   add_nan(A, B): A += B + nan.   restitution(P), restitution_check(P): s and
%   nan from the coefficient at address P.   Terms: prod(X, Y) = X Y.

tree_dofs :- constant(dof_tree, dof_parents).
dof(N - 1) :- tree_dofs, nv(N), N > 0.
dof(D - 1) :- dof(D), D > 0.
later_dof(J, N - 1) :- tree_dofs, slice_size(J, _, N), N > 1.   % a joint's DoFs after its first
later_dof(J, K - 1) :- later_dof(J, K), K > 1.
dof_parent(V + K, V + K - 1) :- later_dof(J, K), idx_v(J, V).
joint_parent(J, Jp) :- seg_joint(R, J, _, _), seg_parent(R, Rp), seg_joint(Rp, Jp, _, _).
has_joint_parent(J) :- joint_parent(J, _).
dof_parent(V, P + M - 1) :- tree_dofs, idx_v(J, V), slice_size(J, _, _), joint_parent(J, Jp), idx_v(Jp, P),
                            joint_dof(Jp, _, M).
dof_parent(V, -1) :- tree_dofs, idx_v(J, V), slice_size(J, _, _), not has_joint_parent(J).
on_chain(D, D) :- dof(D).
on_chain(D, P) :- on_chain(D, A), dof_parent(A, P), P >= 0.

% unrolled(C, Op, N): closure C of operator Op is printed as statements over N DoFs
unrolled(C, Op, N) :- template(C, tree_statements), closure(C, Op), variant(C, n, N).
% the rows (0 .. rows - 1) and columns of a contact's block
tree_row(C, R - 1) :- unrolled(C, _, _), variant(C, rows, R), R > 0.
tree_row(C, R - 1) :- tree_row(C, R), R > 0.
tree_col(C, K - 1) :- unrolled(C, _, _), variant(C, cols, K), K > 0.
tree_col(C, K - 1) :- tree_col(C, K), K > 0.
% the tip of a contact's chain: the last DoF of the joint that moves its frame
tree_tip(C, T) :- unrolled(C, _, _), tip_dof(C, n(T)).
tree_tip_cols(C, S + D - 1) :- unrolled(C, contact_block, _), variant(C, tip_cols, J), idx_v(J, S),
                               joint_dof(J, _, D).

% ---------------------------------------------------------------- M = L^T L
tree_stmt(C, (0, I, -J), set(e(out, N * I + J), e(in, N * I + J))) :- unrolled(C, ltl_factor, N), on_chain(I, J).
tree_stmt(C, (1, -K, 0), rsqrt(K, e(out, N * K + K))) :- unrolled(C, ltl_factor, N), dof(K).
tree_stmt(C, (1, -K, 1, -I), scale(e(out, N * K + I), K)) :- unrolled(C, ltl_factor, N), on_chain(K, I), I != K.
tree_stmt(C, (1, -K, 2, -I, -J), sub(e(out, N * I + J), e(out, N * K + I), e(out, N * K + J))) :-
    unrolled(C, ltl_factor, N), on_chain(K, I), I != K, on_chain(I, J).
tree_stmt(C, (1, -K, 3), set_d(e(out, N * K + K), K)) :- unrolled(C, ltl_factor, N), dof(K).

% ---------------------------------------------------------------- Y = L^-T J^T, on the chain
tree_stmt(C, (R, -I), solve(e(out, N * R + I), e(jacobian, N * R + I), e(factor, N * I + I))) :-
    unrolled(C, contact_rows, N), tree_row(C, R), tree_tip(C, T), on_chain(T, I).
tree_term(C, (R, -I), -D, prod(e(factor, N * D + I), e(out, N * R + D))) :-
    unrolled(C, contact_rows, N), tree_row(C, R), tree_tip(C, T), on_chain(T, I), on_chain(T, D), D > I.

% ---------------------------------------------------------------- K = Y1 Y2^T over the shared DoFs
tree_stmt(C, (I, J, 0), dot(e(out, I * St + J))) :- unrolled(C, contact_block, _), tree_row(C, I), tree_col(C, J),
    variant(C, stride, St).
tree_term(C, (I, J, 0), -D, prod(e(rows_of, N * I + D), e(cols_of, N * J + D))) :-
    unrolled(C, contact_block, N), tree_row(C, I), tree_col(C, J), tree_tip(C, T1), tree_tip_cols(C, T2),
    on_chain(T1, D), on_chain(T2, D).
tree_stmt(C, (I, J, 1), set(e(out_sym, J * St + I), e(out, I * St + J))) :- unrolled(C, contact_block, _),
    arg(C, out_sym, _), tree_row(C, I), tree_col(C, J), variant(C, stride, St).

% ---------------------------------------------------------------- b = -(1 + r) J v, on the chain
tree_stmt(C, (0,), restitution(e(r, 0))) :- unrolled(C, contact_velocity, _).
tree_stmt(C, (1, I), scaled_dot(e(out, I))) :- unrolled(C, contact_velocity, _), tree_row(C, I).
tree_term(C, (1, I), -D, prod(e(jacobian, N * I + D), e(qd, D))) :- unrolled(C, contact_velocity, N),
    tree_row(C, I), tree_tip(C, T), on_chain(T, D).

% ---------------------------------------------------------------- z += Y^T lambda, on the chain
tree_stmt(C, (-D,), add_dot(e(out, D))) :- unrolled(C, contact_back, _), tree_tip(C, T), on_chain(T, D).
tree_term(C, (-D,), I, prod(e(rows_of, N * I + D), e(impulse, I))) :- unrolled(C, contact_back, N),
    tree_row(C, I), tree_tip(C, T), on_chain(T, D).

% ---------------------------------------------------------------- x = v + L^-1 z
tree_stmt(C, (0,), restitution_check(e(r, 0))) :- unrolled(C, contact_after, _).
tree_stmt(C, (1, I), solve(e(out, I), e(impulse, I), e(factor, N * I + I))) :- unrolled(C, contact_after, N),
    dof(I).
tree_term(C, (1, I), -J, prod(e(factor, N * I + J), e(out, J))) :- unrolled(C, contact_after, N), on_chain(I, J),
    J != I.
tree_stmt(C, (2, I), add_nan(e(out, I), e(qd, I))) :- unrolled(C, contact_after, _), dof(I).
