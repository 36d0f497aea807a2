% mimic.lp -- mimic joints (URDF <mimic> read as Pinocchio's buildModelFromUrdf(..., mimic=True)).
%
% A follower F has no coordinates of its own (nq = nv = 0: no entry in q, qd, qdd, tau); it moves with
% its leader L, k = kl:mimic-multiplier, o = kl:mimic-offset:
%   q(F)   = k q(L) + o
%   qd(F)  = k qd(L)
%   qdd(F) = k qdd(L)
%   tau(L) += k tau(F)        tau(F) = S_F^T f_F, the follower's effort mapped onto its leader
% i.e. qd_ext = G qd and tau = G^T tau_ext, G the (extended joints x joints) coupling matrix.
% The mass matrix is M = G^T M_ext G: an entry of a supporting pair (R, A) with a follower (composite.lp)
% is computed into a scalar of its own and added onto the leaders' entries,
%   M(lead(R), lead(A)) += k_R k_A M_ext(R, A)   (and its mirror; k = 1 for a joint that leads itself)
% The Jacobians' columns (jacobian.lp, jacobian_dot.lp, com.lp) fold the same way, J = J_ext G: a
% follower's column goes to a buffer of its own, then is added onto its leader's,
%   J(:, lead(F)) += k J_ext(:, F)           after every column is written (the end of the final sweep)
% The coupling is no tree recursion for the articulated-body steps: aba, hd, minv and the derivatives
% are refused (mimic_unsupported).
%
% Input facts: mimic_joint(F, L) (F is a kl:mimic-coupled joint that kl:mimics L; k and o are in the
% numeric tables under F's @id).

% follower(F): F is coupled to a leader and has no coordinates of its own.
follower(F) :- mimic_joint(F, _), tree_joint(F).
% mimic_leader(F, L): follower F moves with leader L (a one-DoF joint of the tree, itself no follower).
mimic_leader(F, L) :- mimic_joint(F, L), follower(F), tree_joint(L), not follower(L).

var(mimic_multiplier(F), mimic_multiplier, 1) :- mimic_leader(F, _).
var(mimic_offset(F), mimic_offset, 1) :- mimic_leader(F, _).
constant(mimic_multiplier(F), mimic_multiplier(F)) :- mimic_leader(F, _).
constant(mimic_offset(F), mimic_offset(F)) :- mimic_leader(F, _).

% q(F) = k q(L) + o, before anything of F's segment moves (rank 0 of the outward sweep).
closure(mimic_position(F), affine_scalar) :- mimic_leader(F, _).
arg(mimic_position(F), in, q(L)) :- mimic_leader(F, L).
arg(mimic_position(F), scale, mimic_multiplier(F)) :- mimic_leader(F, _).
arg(mimic_position(F), offset, mimic_offset(F)) :- mimic_leader(F, _).
arg(mimic_position(F), out, q(F)) :- mimic_leader(F, _).

% A continuous leader's q(L) is (cos, sin): q(F) = k atan2(sin, cos) + o (Pinocchio's mimic of an
% unbounded joint), the leader's angle in (-pi, pi].
variant(mimic_position(F), coords, cos_sin) :- mimic_leader(F, L), continuous_joint(L).

% qd(F) = k qd(L), qdd(F) = k qdd(L) (unless the query holds them at zero: nle, gravity).
closure(mimic_velocity(F), scale_scalar) :- mimic_leader(F, _), not constant(qd(F), _).
arg(mimic_velocity(F), in, qd(L)) :- mimic_leader(F, L).
arg(mimic_velocity(F), scale, mimic_multiplier(F)) :- mimic_leader(F, _).
arg(mimic_velocity(F), out, qd(F)) :- mimic_leader(F, _).
closure(mimic_acceleration(F), scale_scalar) :- mimic_leader(F, _), not constant(qdd(F), _).
arg(mimic_acceleration(F), in, qdd(L)) :- mimic_leader(F, L).
arg(mimic_acceleration(F), scale, mimic_multiplier(F)) :- mimic_leader(F, _).
arg(mimic_acceleration(F), out, qdd(F)) :- mimic_leader(F, _).

% tau(L) += k tau(F), after every torque (the final sweep).
closure(mimic_effort(F), scale_add_scalar) :- mimic_leader(F, _).
arg(mimic_effort(F), in, tau(F)) :- mimic_leader(F, _).
arg(mimic_effort(F), scale, mimic_multiplier(F)) :- mimic_leader(F, _).
arg(mimic_effort(F), out, tau(L)) :- mimic_leader(F, L).

site(mimic_position(F), R, outward, 0) :- closure(mimic_position(F), _), seg_joint(R, F, _, _).
site(mimic_velocity(F), R, outward, 0) :- closure(mimic_velocity(F), _), seg_joint(R, F, _, _).
site(mimic_acceleration(F), R, outward, 0) :- closure(mimic_acceleration(F), _), seg_joint(R, F, _, _).
site(mimic_effort(F), R, final, 9) :- closure(mimic_effort(F), _), seg_joint(R, F, _, _).

% -- the mass matrix (composite.lp) ---------------------------------------------------------------------
% coupled_pair(R, A): the supporting pair (R, A) has a follower's segment on either side.
coupled_pair(R, A) :- supports(R, A), seg_joint(R, F, _, _), follower(F).
coupled_pair(R, A) :- supports(R, A), seg_joint(A, F, _, _), follower(F).
% lead(J, L): joint J's rows and columns of M_ext land on joint L's of M.
lead(J, J) :- tree_joint(J), not follower(J).
lead(F, L) :- mimic_leader(F, L).

var(mext(R, A), joint_space_inertia, 1) :- coupled_pair(R, A).
arg(crba_entry(R, A), out, mext(R, A)) :- closure(crba_entry(R, A), _), coupled_pair(R, A).
variant(crba_entry(R, A), once, 1) :- closure(crba_entry(R, A), _), coupled_pair(R, A).
% k_R k_A, the product of the followers' multipliers of the pair's two joints
var(mimic_weight(R, A), mimic_multiplier, 1) :- coupled_pair(R, A).
constant(mimic_weight(R, A), mimic_weight(J, JA)) :- coupled_pair(R, A), seg_joint(R, J, _, _),
                                                     seg_joint(A, JA, _, _).
closure(mimic_mass(R, A), scale_add_scalar) :- coupled_pair(R, A), active(composite).
closure(mimic_mass_mirror(R, A), scale_add_scalar) :- coupled_pair(R, A), R != A, active(composite).
arg(mimic_mass(R, A), in, mext(R, A)) :- closure(mimic_mass(R, A), _).
arg(mimic_mass(R, A), scale, mimic_weight(R, A)) :- closure(mimic_mass(R, A), _).
arg(mimic_mass(R, A), out, elem(mass_matrix, at(L, LA))) :- closure(mimic_mass(R, A), _),
    seg_joint(R, J, _, _), seg_joint(A, JA, _, _), lead(J, L), lead(JA, LA).
arg(mimic_mass_mirror(R, A), in, mext(R, A)) :- closure(mimic_mass_mirror(R, A), _).
arg(mimic_mass_mirror(R, A), scale, mimic_weight(R, A)) :- closure(mimic_mass_mirror(R, A), _).
arg(mimic_mass_mirror(R, A), out, elem(mass_matrix, at(LA, L))) :- closure(mimic_mass_mirror(R, A), _),
    seg_joint(R, J, _, _), seg_joint(A, JA, _, _), lead(J, L), lead(JA, LA).
site(mimic_mass(R, A), A, final, 9) :- closure(mimic_mass(R, A), _).
site(mimic_mass_mirror(R, A), A, final, 9) :- closure(mimic_mass_mirror(R, A), _).
% a free flyer's entries are six wide: no coupling of them here
error(mimic_unsupported, F, crba_with_free_flyer) :- coupled_pair(R, A), seg_free(A), seg_joint(R, F, _, _),
                                                    follower(F).
error(mimic_unsupported, F, crba_with_free_flyer) :- coupled_pair(R, A), seg_free(R), seg_joint(A, F, _, _),
                                                    follower(F).

% -- the Jacobians' columns ------------------------------------------------------------------------------
% column_fold(C, V, F, N): closure C computes follower F's column of matrix V (N rows), to fold onto its
% leader's; folded(C): its output goes to the buffer fold_buffer(C), rows one apart.
column_fold(jac_entry(Fr, A), jac(Fr), F, 6) :- closure(jac_entry(Fr, A), _), seg_joint(A, F, _, _), follower(F).
column_fold(jdot_entry(Fr, A), jac_dot(Fr), F, 6) :- closure(jdot_entry(Fr, A), _), seg_joint(A, F, _, _),
                                                    follower(F).
column_fold(com_column(R), jcom, F, 3) :- closure(com_column(R), _), seg_joint(R, F, _, _), follower(F).
folded(C) :- column_fold(C, _, _, _).
var(fold_buffer(C), jacobian_column, N) :- column_fold(C, _, _, N).
arg(C, out, elem(fold_buffer(C), 0)) :- folded(C).
variant(C, stride, 1) :- folded(C).

closure(fold(C), column_scale_add) :- folded(C).
arg(fold(C), in, fold_buffer(C)) :- folded(C).
arg(fold(C), scale, mimic_multiplier(F)) :- column_fold(C, _, F, _).
arg(fold(C), out, elem(V, col(L))) :- column_fold(C, V, F, _), mimic_leader(F, L).
variant(fold(C), rows, N) :- column_fold(C, _, _, N).
variant(fold(C), stride, M) :- folded(C), nv(M).
% after the last level of the final sweep, when every leader's own column is written
site(fold(C), R, fold, 9) :- folded(C), root(R), segment_ref(R).
order(C, S, M + 1, K) :- needed_closure(C), site(C, _, fold, K), sweep_rank(final, S), max_seg_depth(M).
role(column_scale_add, in, in).      role(column_scale_add, scale, in). role(column_scale_add, out, acc).

% -- errors ----------------------------------------------------------------------------------------------
% A follower of a follower, or of a joint outside the tree, has no leader coordinate.
error(mimic_leader, F, L) :- mimic_joint(F, L), follower(F), not mimic_leader(F, L).
% A follower has no torque of its own to output (it is added to its leader's).
error(mimic_output, F, L) :- wants(_, torque, F), mimic_leader(F, L).
% Pinocchio runs its recursive Newton-Euler, mass matrix and kinematics on mimic joints, not the
% articulated-body (aba, hd, minv) and derivative algorithms (nor the forward kinematics derivatives).
mimic_solver(fpk). mimic_solver(fvk). mimic_solver(fak). mimic_solver(rnea). mimic_solver(nle).
mimic_solver(gravity). mimic_solver(crba). mimic_solver(jacobian). mimic_solver(com). mimic_solver(jacobian_dot).
error(mimic_unsupported, F, S) :- follower(F), solver(_, S), not mimic_solver(S).
