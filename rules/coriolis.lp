% coriolis.lp -- the Coriolis matrix C(q, qd), nv x nv, in Pinocchio's factorization (computeCoriolisMatrix,
% after Echeandia and Wensing), so that C qd + g = nle and dM/dt = C + C^T, from world.lp's composites:
%
%   inward, per segment R:  F(R) = yc(R) dcol(R) + B(vc(R)) col(R)     a wrench per column (Pinocchio's dFdv)
%                           H(R) = B(vc(R))^T col(R)                   (angular: its linear part is zero)
%   entries:                C[A, R] = col(A) . F(R)                    R at or below A: supports(R, A)
%                           C[R, A] = G(R) . dcol(A) + H(R) . col(A)   A strictly above R
% with B = (dY/dt + . x* h) / 2 the subtree's Coriolis operator (dyn2b/momentum.h). Rows and columns are
% velocity DoFs (a joint's block at its idx_v; a free flyer's six in the order of its qd). The entries
% of two joints neither of which is above the other are zero: a branching tree's matrix is cleared first.

var("C", coriolis_matrix, N * N) :- active(coriolis), nv(N).
var(fcol(R), wrench_columns, 6 * N) :- seg_nv(R, N), active(coriolis).
var(hcol(R), torque_columns, 3 * N) :- seg_nv(R, N), active(coriolis).
shape("C", matrix(N, N)) :- output("C"), nv(N).

% two segments below one parent: joints of which neither is above the other
coriolis_branches :- seg_parent(R1, P), seg_parent(R2, P), R1 < R2, active(coriolis).
closure(coriolis_zero, zero_array) :- coriolis_branches.
arg(coriolis_zero, out, "C") :- closure(coriolis_zero, _).
variant(coriolis_zero, n, N * N) :- closure(coriolis_zero, _), nv(N).

closure(coriolis_cols(R), coriolis_cols) :- seg_parent(R, _), active(coriolis).
arg(coriolis_cols(R), inertia, yc(R)) :- closure(coriolis_cols(R), _).
arg(coriolis_cols(R), variation, vc(R)) :- closure(coriolis_cols(R), _).
arg(coriolis_cols(R), col, col(R)) :- closure(coriolis_cols(R), _).
arg(coriolis_cols(R), dcol, dcol(R)) :- closure(coriolis_cols(R), _).
arg(coriolis_cols(R), out, fcol(R)) :- closure(coriolis_cols(R), _).
arg(coriolis_cols(R), out_t, hcol(R)) :- closure(coriolis_cols(R), _).
variant(coriolis_cols(R), n, N) :- closure(coriolis_cols(R), _), seg_nv(R, N).

closure(coriolis_up(R, A), coriolis_entries_up) :- supports(R, A), active(coriolis).
arg(coriolis_up(R, A), col, col(A)) :- closure(coriolis_up(R, A), _).
arg(coriolis_up(R, A), force, fcol(R)) :- closure(coriolis_up(R, A), _).
arg(coriolis_up(R, A), out, elem("C", at(JA, J))) :- closure(coriolis_up(R, A), _),
                                                     seg_joint(R, J, _, _), seg_joint(A, JA, _, _).
variant(coriolis_up(R, A), n, N) :- closure(coriolis_up(R, A), _), seg_nv(A, N).
variant(coriolis_up(R, A), m, M) :- closure(coriolis_up(R, A), _), seg_nv(R, M).
variant(coriolis_up(R, A), stride, N) :- closure(coriolis_up(R, A), _), nv(N).

closure(coriolis_down(R, A), coriolis_entries_down) :- supports(R, A), R != A, active(coriolis).
arg(coriolis_down(R, A), cols, gcol(R)) :- closure(coriolis_down(R, A), _).
arg(coriolis_down(R, A), tcols, hcol(R)) :- closure(coriolis_down(R, A), _).
arg(coriolis_down(R, A), col, col(A)) :- closure(coriolis_down(R, A), _).
arg(coriolis_down(R, A), dcol, dcol(A)) :- closure(coriolis_down(R, A), _).
arg(coriolis_down(R, A), out, elem("C", at(J, JA))) :- closure(coriolis_down(R, A), _),
                                                       seg_joint(R, J, _, _), seg_joint(A, JA, _, _).
variant(coriolis_down(R, A), n, N) :- closure(coriolis_down(R, A), _), seg_nv(R, N).
variant(coriolis_down(R, A), m, M) :- closure(coriolis_down(R, A), _), seg_nv(A, M).
variant(coriolis_down(R, A), stride, N) :- closure(coriolis_down(R, A), _), nv(N).

site(coriolis_zero, R, outward, 0) :- closure(coriolis_zero, _), root(R), segment_ref(R).
site(coriolis_cols(R), R, inward, 1) :- closure(coriolis_cols(R), _).
site(coriolis_up(R, A), R, inward, 2) :- closure(coriolis_up(R, A), _).
site(coriolis_down(R, A), R, inward, 2) :- closure(coriolis_down(R, A), _).

error(no_joints, none, none) :- active(coriolis), nv(0).

role(coriolis_cols, inertia, in).    role(coriolis_cols, variation, in). role(coriolis_cols, col, in).
role(coriolis_cols, dcol, in).       role(coriolis_cols, out, out).   role(coriolis_cols, out_t, out).
role(coriolis_entries_up, col, in).  role(coriolis_entries_up, force, in). role(coriolis_entries_up, out, out).
role(coriolis_entries_down, cols, in). role(coriolis_entries_down, tcols, in).
role(coriolis_entries_down, col, in). role(coriolis_entries_down, dcol, in). role(coriolis_entries_down, out, out).
