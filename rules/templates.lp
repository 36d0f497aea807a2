% templates.lp -- the macro of codegen/templates/operators.c.j2 that prints a closure the rules name no
% kernel calls for (calls.lp): what the emitter prints is a derived, proven fact, not a choice of its own.
%
%   template(C, M):        closure C is printed by macro M (the IR's "template"; extension operators'
%                          macros are extensions.c.j2's, by the same name).
%   kind_template(Op, K, M): on a joint of kind K (free: six DoF, S = I; spherical: three, S = [I3; 0]),
%                          operator Op's step is macro M; on a one-DoF joint, the operator's own.
%
% Each form below is one variant of the operator (the variant facts of the rule files that make the
% closure); a closure none of them names is printed by its kind's macro, else by its operator's. The
% operators calls.lp names calls for have no macro of their own (codegen/emit.py refuses a template
% without one, naming the closure).

called(C) :- call(C, _, _, _).

% ---------------------------------------------------------------- by joint kind
kind_template(aba_to_parent, free, aba_to_parent_free).
kind_template(copy_scalar, free, copy_free).               % hybrid dynamics: one-DoF steps on 6-vectors
kind_template(add_scalar, free, add_free).
kind_template(scale_add_scalar, free, scale_add_free).
kind_template(constraint_energy, free, constraint_energy_free).
kind_template(constraint_coupling, free, constraint_coupling_free).
kind_template(aba_project, spherical, aba_project_spherical).
kind_template(aba_to_parent, spherical, aba_to_parent_spherical).
kind_template(aba_accel, spherical, aba_accel_spherical).
kind_template(copy_scalar, spherical, copy_spherical).     % ... on 3-vectors, D^-1 a 3 x 3
kind_template(add_scalar, spherical, add_spherical).
kind_template(scale_add_scalar, spherical, scale_add_spherical).
kind_template(constraint_energy, spherical, constraint_energy_spherical).
kind_template(constraint_coupling, spherical, constraint_coupling_spherical).

% ---------------------------------------------------------------- forms of one operator
% form(C, M): the variant of closure C that macro M prints.
form(C, mass_entry_n) :- closure(C, mass_entry), variant(C, n, _).              % n column forces
form(C, wrench_move_n) :- closure(C, wrench_move), variant(C, n, _).
form(C, constraint_coupling_free_diagonal) :- closure(C, constraint_coupling), variant(C, once, _),
    variant(C, kind, free).                                                     % drivers.lp
form(C, constraint_coupling_spherical_diagonal) :- closure(C, constraint_coupling), variant(C, once, _),
    variant(C, kind, spherical).
form(C, constraint_coupling_diagonal) :- closure(C, constraint_coupling), variant(C, once, _),
    not variant(C, kind, free), not variant(C, kind, spherical).
form(C, constraint_rhs_classical) :- closure(C, constraint_rhs), variant(C, classical, _).   % CONTACT_3D
solve_template(cholesky, constraint_solve_cholesky).                          % policy_constraint_solve.lp
solve_template(damped, constraint_solve_damped).
solve_template(svd, constraint_solve_svd).
solve_template(lstsq, constraint_solve_lstsq).
form(C, M) :- closure(C, constraint_solve_policy), variant(C, method, X), solve_template(X, M).
form(C, constraint_solve_lstsq) :- closure(C, constraint_solve), variant(C, method, lstsq).
% grasp_blocks.lp: a free joint's block steps, and a block's coupling with itself
form(C, block_energy_free) :- closure(C, block_energy), variant(C, kind, free).
form(C, block_u_free) :- closure(C, block_u), variant(C, kind, free).
form(C, block_coupling_free_diagonal) :- closure(C, block_coupling), variant(C, kind, free), variant(C, once, _).
form(C, block_coupling_free) :- closure(C, block_coupling), variant(C, kind, free), not variant(C, once, _).
form(C, block_coupling_diagonal) :- closure(C, block_coupling), not variant(C, kind, free), variant(C, once, _).
form(C, kkt_correct_block) :- closure(C, kkt_correct), variant(C, n, N), N > 1.  % policy_closed_chain.lp
grasp_template(weld, grasp_wrench_weld).                                      % grasps.lp
grasp_template(point_contact, grasp_wrench_point_contact).
form(C, M) :- closure(C, grasp_wrench), variant(C, grasp, K), grasp_template(K, M).
form(C, affine_angle_cs) :- closure(C, affine_scalar), variant(C, coords, cos_sin).   % a continuous leader
% tree_solve.py's statements, unrolled over the tree's indices (impulse.lp without unrolled_tree calls)
tree_template(ltl_factor; contact_rows; contact_block; contact_velocity; contact_back; contact_after).
form(C, tree_statements) :- closure(C, Op), tree_template(Op).

% ---------------------------------------------------------------- the template
formed(C) :- form(C, _).
kind_formed(C) :- closure(C, Op), variant(C, kind, K), kind_template(Op, K, _).
template(C, M) :- form(C, M), not called(C).
template(C, M) :- closure(C, Op), not called(C), not formed(C), variant(C, kind, K), kind_template(Op, K, M).
template(C, Op) :- closure(C, Op), not called(C), not formed(C), not kind_formed(C).
