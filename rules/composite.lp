% composite.lp -- the joint-space inertia matrix by the composite-rigid-body algorithm (RBDA Table 6.2).
%
%   inward:   Ic(R) = I(R) + sum over the children C of R of X_C^* Ic(C)      composite inertia, in R
%   column:   F(R, R) = Ic(R) S_R                                            S_R the motion subspace
%   support:  F(R, Ap) = X_A^* F(R, A)          for supports(R, A) and A's parent Ap moving
%   entries:  M(R, A) = M(A, R) = S_A^T F(R, A)  one per supporting pair: the sparsity of M
% M is nv x nv, full (both triangles written) and row-major; entries of no supporting pair are zero.
% Signs: S is the joint's own coordinate along +axis times its sign (see articulated.lp).
% A free flyer (six DoF, S = [0 I; I 0] for qd = [linear; angular]) has a 6 x 6 block and six column
% forces F(R, R) = Ic(R) S; its entries with the joints it supports are six values along M's row and
% column (variant stride: nv, the row length). Rows and columns count DoFs (nv(N), support.lp).
% A spherical joint (S = [I3; 0]) has three column forces F(R, R) = Ic(R) S, carried inward together
% (variant n: 3), and its entries with a supporting joint A are the 3 x nv(A) block S_A^T F(R, A)
% (three torques of each force when A is spherical too, its 3 x 3 diagonal block when A = R).

needs_rel :- active(composite).
active(support) :- active(composite).

var(ic(R), rigid_body_inertia, 13) :- seg_parent(R, _).
var(cforce(R, A), wrench, 6 * D) :- supports(R, A), seg_nv(R, D).
var(mass_matrix, joint_space_inertia, N * N) :- active(composite), nv(N).

% The entries no pair writes are zero: the matrix is cleared once.
closure(crba_zero, zero_array) :- active(composite).
arg(crba_zero, out, mass_matrix) :- closure(crba_zero, _).
variant(crba_zero, n, N * N) :- closure(crba_zero, _), nv(N).

closure(composite_init(R), inertia_copy) :- seg_parent(R, _), active(composite).
arg(composite_init(R), in, inertia(R)) :- closure(composite_init(R), _).
arg(composite_init(R), out, ic(R)) :- closure(composite_init(R), _).

closure(composite_up(R), inertia_to_parent) :- seg_parent(R, Rp), seg_parent(Rp, _), active(composite).
arg(composite_up(R), rel, V) :- closure(composite_up(R), _), rel_of(R, V).
arg(composite_up(R), child, ic(R)) :- closure(composite_up(R), _).
arg(composite_up(R), parent, ic(Rp)) :- closure(composite_up(R), _), seg_parent(R, Rp).

closure(crba_column(R), inertia_column) :- seg_parent(R, _), active(composite).
arg(crba_column(R), inertia, ic(R)) :- closure(crba_column(R), _).
arg(crba_column(R), out, cforce(R, R)) :- closure(crba_column(R), _).
variant(crba_column(R), V, X) :- closure(crba_column(R), _), seg_variant(R, V, X).

closure(crba_up(R, A), wrench_move) :- supports(R, A), seg_parent(A, Ap), seg_parent(Ap, _).
arg(crba_up(R, A), rel, V) :- closure(crba_up(R, A), _), rel_of(A, V).
arg(crba_up(R, A), in, cforce(R, A)) :- closure(crba_up(R, A), _).
arg(crba_up(R, A), out, cforce(R, Ap)) :- closure(crba_up(R, A), _), seg_parent(A, Ap).
variant(crba_up(R, A), n, D) :- closure(crba_up(R, A), _), seg_spherical(R), seg_nv(R, D).
% A free flyer's six columns are moved up only from a floating base (its parent the root): below a moving
% joint its column forces are not derived.
error(free_flyer_not_base, J, Q) :- needed_closure(crba_up(R, _)), seg_joint(R, J, _, _), joint_kind(J, free),
        solver(_, Q).

closure(crba_entry(R, A), mass_entry) :- supports(R, A).
arg(crba_entry(R, A), force, cforce(R, A)) :- closure(crba_entry(R, A), _).
% (an entry of a mimic follower goes to a scalar of its own and onto its leader's entry: mimic.lp)
arg(crba_entry(R, A), out, elem(mass_matrix, at(J, JA))) :- closure(crba_entry(R, A), _), not coupled_pair(R, A),
                                                           seg_joint(R, J, _, _), seg_joint(A, JA, _, _).
arg(crba_entry(R, A), out_sym, elem(mass_matrix, at(JA, J))) :- closure(crba_entry(R, A), _), R != A,
                                                               not coupled_pair(R, A),
                                                               seg_joint(R, J, _, _), seg_joint(A, JA, _, _).
variant(crba_entry(R, A), V, X) :- closure(crba_entry(R, A), _), seg_variant(A, V, X).
variant(crba_entry(R, R), once, 1) :- closure(crba_entry(R, R), _).
variant(crba_entry(R, A), stride, N) :- closure(crba_entry(R, A), _), seg_variant(A, kind, free), nv(N).
variant(crba_entry(R, A), stride, N) :- closure(crba_entry(R, A), _), seg_spherical(A), nv(N).
variant(crba_entry(R, A), stride, N) :- closure(crba_entry(R, A), _), seg_spherical(R), nv(N).
variant(crba_entry(R, A), n, D) :- closure(crba_entry(R, A), _), seg_spherical(R), seg_nv(R, D).

site(crba_zero, R, outward, 0) :- closure(crba_zero, _), root(R), segment_ref(R).
site(composite_init(R), R, outward, 6) :- closure(composite_init(R), _).
site(crba_column(R), R, inward, 3) :- closure(crba_column(R), _).
site(crba_entry(R, A), A, inward, 4) :- closure(crba_entry(R, A), _).
site(crba_up(R, A), A, inward, 5) :- closure(crba_up(R, A), _).
site(composite_up(R), R, inward, 6) :- closure(composite_up(R), _).

error(no_joints, none, none) :- active(composite), nv(0).
