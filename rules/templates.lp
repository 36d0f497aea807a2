% templates.lp -- the macro of codegen/templates/operators.c.j2 that prints each closure: the statement
% block of its kernel calls (calls.lp), or for a closure without calls the macro of its form. What the
% emitter prints is a derived, proven fact, not a choice of its own.
%
%   template(C, M):        closure C is printed by macro M (the IR's "template"; extension operators'
%                          macros are extensions.c.j2's, by the same name): a closure with calls by the
%                          statement block that holds them, one without by the macro of its form.
%   call_arg(C, K, A):     step K of closure C passes the argument term A (call/4's Args taken apart).
%   op_block(Op, M):       at a joint of one DoF, operator Op's calls print in statement block M.
%   temp_block(T, M):      statement block M declares the calls' temporary tmp(T).
%   template_axis(C, V):   templated closure C's general-axis kernel takes the constant unit axis V.
%   kind_template(Op, K, M): on a joint of kind K (free: six DoF, S = I; spherical: three, S = [I3; 0]),
%                          operator Op's step is macro M; on a one-DoF joint, the operator's own.
%
% A closure with calls (calls.lp) prints them one statement each, or in a statement block that declares
% what they share: its operator's own at a joint of one DoF (D and its inverse; the reduced Ia), else the
% block of the temporary its calls pass (a pose X_, a 6-vector t, a joint's n column forces f_).
%
% For a closure without calls, each form below is one variant of the operator (the variant facts of the
% rule files that make the closure); a closure none of them names is printed by its kind's macro, else by
% its operator's. The operators calls.lp names calls for have no macro of their own (codegen/emit.py
% refuses a template without one, naming the closure).

called(C) :- call(C, _, _, _).

% ---------------------------------------------------------------- closures with calls
% one rule per arity (the kernels take at most 13 arguments)
call_arg(C, K, A1) :- call(C, K, _, (A1,)).
call_arg(C, K, (A1; A2)) :- call(C, K, _, (A1, A2)).
call_arg(C, K, (A1; A2; A3)) :- call(C, K, _, (A1, A2, A3)).
call_arg(C, K, (A1; A2; A3; A4)) :- call(C, K, _, (A1, A2, A3, A4)).
call_arg(C, K, (A1; A2; A3; A4; A5)) :- call(C, K, _, (A1, A2, A3, A4, A5)).
call_arg(C, K, (A1; A2; A3; A4; A5; A6)) :- call(C, K, _, (A1, A2, A3, A4, A5, A6)).
call_arg(C, K, (A1; A2; A3; A4; A5; A6; A7)) :- call(C, K, _, (A1, A2, A3, A4, A5, A6, A7)).
call_arg(C, K, (A1; A2; A3; A4; A5; A6; A7; A8)) :- call(C, K, _, (A1, A2, A3, A4, A5, A6, A7, A8)).
call_arg(C, K, (A1; A2; A3; A4; A5; A6; A7; A8; A9)) :- call(C, K, _, (A1, A2, A3, A4, A5, A6, A7, A8, A9)).
call_arg(C, K, (A1; A2; A3; A4; A5; A6; A7; A8; A9; A10)) :-
    call(C, K, _, (A1, A2, A3, A4, A5, A6, A7, A8, A9, A10)).
call_arg(C, K, (A1; A2; A3; A4; A5; A6; A7; A8; A9; A10; A11)) :-
    call(C, K, _, (A1, A2, A3, A4, A5, A6, A7, A8, A9, A10, A11)).
call_arg(C, K, (A1; A2; A3; A4; A5; A6; A7; A8; A9; A10; A11; A12)) :-
    call(C, K, _, (A1, A2, A3, A4, A5, A6, A7, A8, A9, A10, A11, A12)).
call_arg(C, K, (A1; A2; A3; A4; A5; A6; A7; A8; A9; A10; A11; A12; A13)) :-
    call(C, K, _, (A1, A2, A3, A4, A5, A6, A7, A8, A9, A10, A11, A12, A13)).

op_block(aba_project, aba_project_calls).          % D = S^T IA S into D, then dinv = 1 / D and u
op_block(aba_project_u, aba_project_u_calls).      % u = tau - S^T pA
op_block(aba_factor, minv_project_calls).          % D, then dinv = 1 / D
op_block(minv_project, minv_project_calls).
op_block(aba_to_parent, aba_to_parent_calls).      % the reduced Ia, carried to the parent
op_block(minv_reduce, aba_to_parent_calls).
op_block(aba_accel, aba_accel_calls).              % qdd, stored with the joint's sign
temp_block(x, pose_temp_calls).
temp_block(t, screw_temp_calls).
temp_block(f, force_temp_calls).
% multi_dof(C): C's joint has several DoF (free, spherical); own_block(C): C's calls print in its operator's
% block; temp_blocked(C): in the block of a temporary they pass
multi_dof(C) :- variant(C, kind, (free; spherical)).
own_block(C) :- called(C), closure(C, Op), op_block(Op, _), not multi_dof(C).
temp_blocked(C) :- called(C), not own_block(C), call_arg(C, _, tmp(T)), temp_block(T, _).
template(C, M) :- own_block(C), closure(C, Op), op_block(Op, M).
template(C, M) :- called(C), not own_block(C), call_arg(C, _, tmp(T)), temp_block(T, M).
template(C, calls) :- called(C), not own_block(C), not temp_blocked(C).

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
% impulse.lp's steps unrolled over the DoF tree (impulse_tree.lp's statements; without unrolled_tree calls)
tree_template(ltl_factor; contact_rows; contact_block; contact_velocity; contact_back; contact_after).
form(C, tree_statements) :- closure(C, Op), tree_template(Op).

% ---------------------------------------------------------------- the template
formed(C) :- form(C, _).
kind_formed(C) :- closure(C, Op), variant(C, kind, K), kind_template(Op, K, _).
template(C, M) :- form(C, M), not called(C).
template(C, M) :- closure(C, Op), not called(C), not formed(C), variant(C, kind, K), kind_template(Op, K, M).
template(C, Op) :- closure(C, Op), not called(C), not formed(C), not kind_formed(C).

% a general axis (dir(D)) is the model's direction, passed as the constant calls.lp makes of every joint axis
template_axis(C, axis(dir(D))) :- closure(C, _), not called(C), variant(C, axis, dir(D)).
needed(V) :- template_axis(C, V), needed_closure(C).
