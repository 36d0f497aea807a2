% impulse.lp -- impulse dynamics: the velocity just after an impact and the contacts' impulses
% (Pinocchio's impulseDynamics with RigidConstraintModels on frames, LOCAL, without proximal damping):
%
%   M = L^T L                                    the CRBA's M (composite.lp), factored along the DoF tree
%                                                (Featherstone's LTL: no fill-in, dyn2b/contact.h)
%   per contact c on frame F with k rows (3d: the velocity of F's origin; 6d: F's spatial velocity):
%     J_c = the first k rows of J(F)             F's LOCAL Jacobian, rows [linear; angular] (jacobian.lp)
%     Y_c = L^-T J_c^T                           b_c = -(1 + r) J_c v        (on the DoFs moving F only)
%   K[c, c'] = Y_c^T Y_c'                        K = Jc M^-1 Jc^T, block by block
%   impulse_c = K^-1 b                           Cholesky (NaN when K is singular: dependent contacts)
%   dq_after = v + L^-1 (sum over c of Y_c impulse_c)        = v + M^-1 Jc^T impulse_c
% v is the velocity before the impact (the input qd), r the restitution coefficient (input r_coeff, in
% [0, 1]; NaN outside), so that J_c dq_after = -r J_c v. impulse_c stacks the impulses on the robot,
% [linear; angular] in each contact frame's axes (3d: linear), the contacts in the order of their IRIs.

active(composite) :- active(impulse).
active(jacobian) :- active(impulse).
has_reference :- active(impulse).
reference(local) :- active(impulse).

% impulse_contact(K, F, S): contact K on frame F constrains S rows; contact_at(K, O): its rows start at O.
contact_size(contact_3d, 3).  contact_size(contact_6d, 6).
impulse_contact(K, F, S) :- contact(Q, K, F, T), solver(Q, impulse), contact_size(T, S).
contact_at(K, O) :- impulse_contact(K, _, _), O = #sum{ S, K2 : impulse_contact(K2, _, S), K2 < K }.
contact_rows(M) :- M = #sum{ S, K : impulse_contact(K, _, S) }, M > 0.
jac_of(F) :- impulse_contact(_, F, _).
% contact_joint(K, J): J moves contact K's frame (its last DoF is the tip of the contact's chain of DoFs)
contact_joint(K, J) :- impulse_contact(K, F, _), seg(F, R), seg_joint(R, J, _, _).

var(joint_array(qd), joint_velocity, N) :- active(impulse), nv(N).
var(r_coeff, restitution_coefficient, 1) :- active(impulse).
var(mass_factor, joint_space_cholesky_factor, N * N) :- active(impulse), nv(N).
var(dof_tree, dof_parents, N) :- active(impulse), nv(N).
constant(dof_tree, dof_parents) :- active(impulse).
var(contact_y(K), contact_columns, S * N) :- impulse_contact(K, _, S), nv(N).
var(contact_matrix, contact_inverse_inertia, M * M) :- contact_rows(M).
var(contact_rhs, contact_velocity_change, M) :- contact_rows(M).
var(contact_back, joint_impulse, N) :- active(impulse), nv(N).
var("impulse_c", contact_impulse, M) :- contact_rows(M).
var("dq_after", joint_velocity_after, N) :- active(impulse), nv(N).

closure(impulse_factor, ltl_factor) :- active(impulse).
arg(impulse_factor, tree, dof_tree) :- closure(impulse_factor, _).
arg(impulse_factor, in, mass_matrix) :- closure(impulse_factor, _).
arg(impulse_factor, out, mass_factor) :- closure(impulse_factor, _).
variant(impulse_factor, n, N) :- closure(impulse_factor, _), nv(N).

closure(contact_rows(K), contact_rows) :- impulse_contact(K, _, _).
arg(contact_rows(K), factor, mass_factor) :- closure(contact_rows(K), _).
arg(contact_rows(K), jacobian, jac(F)) :- closure(contact_rows(K), _), impulse_contact(K, F, _).
arg(contact_rows(K), tree, dof_tree) :- closure(contact_rows(K), _).
variant(contact_rows(K), tip, J) :- closure(contact_rows(K), _), contact_joint(K, J).
arg(contact_rows(K), out, contact_y(K)) :- closure(contact_rows(K), _).
variant(contact_rows(K), rows, S) :- closure(contact_rows(K), _), impulse_contact(K, _, S).
variant(contact_rows(K), n, N) :- closure(contact_rows(K), _), nv(N).

closure(contact_velocity(K), contact_velocity) :- impulse_contact(K, _, _).
arg(contact_velocity(K), jacobian, jac(F)) :- closure(contact_velocity(K), _), impulse_contact(K, F, _).
arg(contact_velocity(K), qd, joint_array(qd)) :- closure(contact_velocity(K), _).
arg(contact_velocity(K), r, r_coeff) :- closure(contact_velocity(K), _).
arg(contact_velocity(K), tree, dof_tree) :- closure(contact_velocity(K), _).
variant(contact_velocity(K), tip, J) :- closure(contact_velocity(K), _), contact_joint(K, J).
arg(contact_velocity(K), out, elem(contact_rhs, O)) :- closure(contact_velocity(K), _), contact_at(K, O).
variant(contact_velocity(K), rows, S) :- closure(contact_velocity(K), _), impulse_contact(K, _, S).
variant(contact_velocity(K), n, N) :- closure(contact_velocity(K), _), nv(N).

closure(contact_block(K1, K2), contact_block) :- impulse_contact(K1, _, _), impulse_contact(K2, _, _), K1 <= K2.
arg(contact_block(K1, K2), tree, dof_tree) :- closure(contact_block(K1, K2), _).
variant(contact_block(K1, K2), tip, J) :- closure(contact_block(K1, K2), _), contact_joint(K1, J).
variant(contact_block(K1, K2), tip_cols, J) :- closure(contact_block(K1, K2), _), contact_joint(K2, J).
arg(contact_block(K1, K2), rows_of, contact_y(K1)) :- closure(contact_block(K1, K2), _).
arg(contact_block(K1, K2), cols_of, contact_y(K2)) :- closure(contact_block(K1, K2), _).
arg(contact_block(K1, K2), out, elem(contact_matrix, O1 * M + O2)) :- closure(contact_block(K1, K2), _),
                                                                     contact_at(K1, O1), contact_at(K2, O2),
                                                                     contact_rows(M).
arg(contact_block(K1, K2), out_sym, elem(contact_matrix, O2 * M + O1)) :- closure(contact_block(K1, K2), _),
                                                                         K1 < K2, contact_at(K1, O1),
                                                                         contact_at(K2, O2), contact_rows(M).
variant(contact_block(K1, K2), rows, S) :- closure(contact_block(K1, K2), _), impulse_contact(K1, _, S).
variant(contact_block(K1, K2), cols, S) :- closure(contact_block(K1, K2), _), impulse_contact(K2, _, S).
variant(contact_block(K1, K2), n, N) :- closure(contact_block(K1, K2), _), nv(N).
variant(contact_block(K1, K2), stride, M) :- closure(contact_block(K1, K2), _), contact_rows(M).

closure(impulse_solve, spd_solve) :- contact_rows(_).
arg(impulse_solve, in, contact_matrix) :- closure(impulse_solve, _).
arg(impulse_solve, rhs, contact_rhs) :- closure(impulse_solve, _).
arg(impulse_solve, out, "impulse_c") :- closure(impulse_solve, _).
variant(impulse_solve, m, M) :- closure(impulse_solve, _), contact_rows(M).

closure(contact_back_zero, zero_array) :- active(impulse).
arg(contact_back_zero, out, contact_back) :- closure(contact_back_zero, _).
variant(contact_back_zero, n, N) :- closure(contact_back_zero, _), nv(N).

closure(contact_back(K), contact_back) :- impulse_contact(K, _, _).
arg(contact_back(K), rows_of, contact_y(K)) :- closure(contact_back(K), _).
arg(contact_back(K), impulse, elem("impulse_c", O)) :- closure(contact_back(K), _), contact_at(K, O).
arg(contact_back(K), tree, dof_tree) :- closure(contact_back(K), _).
variant(contact_back(K), tip, J) :- closure(contact_back(K), _), contact_joint(K, J).
arg(contact_back(K), out, contact_back) :- closure(contact_back(K), _).
variant(contact_back(K), rows, S) :- closure(contact_back(K), _), impulse_contact(K, _, S).
variant(contact_back(K), n, N) :- closure(contact_back(K), _), nv(N).

closure(impulse_after, contact_after) :- active(impulse).
arg(impulse_after, tree, dof_tree) :- closure(impulse_after, _).
arg(impulse_after, factor, mass_factor) :- closure(impulse_after, _).
arg(impulse_after, impulse, contact_back) :- closure(impulse_after, _).
arg(impulse_after, qd, joint_array(qd)) :- closure(impulse_after, _).
arg(impulse_after, r, r_coeff) :- closure(impulse_after, _).
arg(impulse_after, out, "dq_after") :- closure(impulse_after, _).
variant(impulse_after, n, N) :- closure(impulse_after, _), nv(N).

% after the CRBA's inward sweep and the Jacobians' outward one, at the root
site(contact_back_zero, R, outward, 0) :- closure(contact_back_zero, _), root(R), segment_ref(R).
site(impulse_factor, R, final, 1) :- closure(impulse_factor, _), root(R), segment_ref(R).
site(contact_rows(K), R, final, 2) :- closure(contact_rows(K), _), root(R), segment_ref(R).
site(contact_velocity(K), R, final, 2) :- closure(contact_velocity(K), _), root(R), segment_ref(R).
site(contact_block(K1, K2), R, final, 3) :- closure(contact_block(K1, K2), _), root(R), segment_ref(R).
site(impulse_solve, R, final, 4) :- closure(impulse_solve, _), root(R), segment_ref(R).
site(contact_back(K), R, final, 5) :- closure(contact_back(K), _), root(R), segment_ref(R).
site(impulse_after, R, final, 6) :- closure(impulse_after, _), root(R), segment_ref(R).

has_contact :- impulse_contact(_, _, _).
error(no_contacts, Q, none) :- solver(Q, impulse), not has_contact.
error(contact_unsupported, K, S) :- contact(Q, K, _, _), solver(Q, S), S != impulse.
error(unknown_contact_frame, K, F) :- contact(_, K, F, _), not seg(F, _).
error(contact_on_root, K, F) :- impulse_contact(K, F, _), seg(F, R), root(R).
error(contact_twice, K2, F) :- impulse_contact(K1, F, _), impulse_contact(K2, F, _), K1 < K2.

role(ltl_factor, tree, in).          role(ltl_factor, in, in).        role(ltl_factor, out, out).
role(contact_rows, tree, in).        role(contact_velocity, tree, in). role(contact_block, tree, in).
role(contact_back, tree, in).        role(contact_after, tree, in).
role(contact_rows, factor, in).      role(contact_rows, jacobian, in). role(contact_rows, out, out).
role(contact_velocity, jacobian, in). role(contact_velocity, qd, in). role(contact_velocity, r, in).
role(contact_velocity, out, out).
role(contact_block, rows_of, in).    role(contact_block, cols_of, in). role(contact_block, out, out).
role(contact_block, out_sym, out).
role(spd_solve, in, in).             role(spd_solve, rhs, in).        role(spd_solve, out, out).
role(contact_back, rows_of, in).     role(contact_back, impulse, in). role(contact_back, out, acc).
role(contact_after, factor, in).     role(contact_after, impulse, in). role(contact_after, qd, in).
role(contact_after, r, in).
role(contact_after, out, out).
