% calls.lp -- the dyn2b kernels each closure calls, in order, with their arguments: what the C prints.
%
%   call(C, K, Kernel, Args): step K (1, 2, ...) of closure C calls dyn2b function Kernel (its C name,
%                             a kernel of the catalogue, kernels.lp) with the argument tuple Args.
%   ret(C, K, Out, Sign):     step K returns a scalar that is stored into Out times Sign (1 or -1).
%   trig(J):                  cos and sin of joint J's angle are computed once, before the steps.
%   jsign(C, S):              closure C's joint coordinate is S times the coordinate along the axis its
%                             kernels take (the joint's sign times the principal axis's sign).
%   at_rest(V):               variable V is a zero motion (a fixed root's twist or acceleration).
%   call_axis(C, K, I, V):    step K of closure C passes the constant unit axis V as its kernel's
%                             parameter I (0: the first), the others being Args in order.
%
% Arguments: v(V) the variable V (an array: its address; a scalar: its value), neg(A) the argument A
% negated, addr(A) the address of A, ptr(A) A as an address (an array as it is, an element or a scalar by
% its address: the whole-body kernels take every argument so), cq(J) and sq(J) cos and sin of joint J's
% angle (trig), e(V, I) element I of V, n(N) the integer N (0 also a null array), tmp(T) a temporary of
% the closure's statement block (d: D, ia: a 6 x 6 Ia, x: a pose, t: a 6-vector, f: a joint's n column
% forces), mul(A, B) the product A B.
% A joint kernel is chosen by its family, the joint's kind and axis (joint_kernel/4 of kernels.lp).
% Without call facts, printed by the macro templates.lp derives for them (template/2): the scalar
% assignments of the motion drivers and mimic joints (copy, add, scale-add, affine), the constraint-space
% sums and solves of hybrid dynamics, loops and grasps (drivers.lp, loops.lp, grasp_blocks.lp,
% policy_closed_chain.lp); a general axis's there takes a constant the lowering makes.

% ---------------------------------------------------------------- joint kernels
jsign(C, S * A) :- variant(C, sign, S), variant(C, axis, principal(_, A)).
jsign(C, 1) :- variant(C, kind, (free; spherical)).
jsign(C, S) :- variant(C, sign, S), variant(C, axis, dir(_)).

% jaxis(C, Ax): the axis in the name of closure C's joint kernels (general: a direction they take).
jaxis(C, Ax) :- variant(C, axis, principal(Ax, _)).
jaxis(C, general) :- variant(C, axis, dir(_)).
jaxis(C, none) :- variant(C, kind, (free; spherical)).

% axis(A): the unit vector of joint axis A as a constant (3 entries, no unit): a general axis dir(D) is
% the model's direction D, a principal one principal(Ax, S) the signed unit vector along Ax. A kernel
% with an axis parameter (axis_param, kernels.lp) takes it there: a general axis's joint kernels, and
% the loop checks (any axis).
call_axis(C, K, I, axis(A)) :- call(C, K, Kn, _), axis_param(Kn, I), variant(C, axis, A).
% Every joint axis of the model is such a constant (needed only where a call takes it): so the constants
% do not depend on the calls, whose choice reads the variants (calls, constants, at_rest and variants are
% strata, not one recursive component).
var(axis(A), unit_axis, 3) :- joint_axis(_, A).
constant(axis(A), unit_axis(A)) :- joint_axis(_, A).
needed(V) :- call_axis(C, _, _, V), needed_closure(C).

% jk(C, F, Kn): closure C's joint kernel of family F is Kn.
jk(C, F, Kn) :- variant(C, kind, Kind), jaxis(C, Ax), joint_kernel(F, Kind, Ax, Kn).

% jv(C, R, A): argument R of closure C, a joint coordinate (q, qd, qdd), signed along the kernel's axis.
coordinate(q; qd; qdd).
jv(C, R, v(V)) :- coordinate(R), arg(C, R, V), jsign(C, 1).
jv(C, R, neg(v(V))) :- coordinate(R), arg(C, R, V), jsign(C, -1).

at_rest(V) :- constant(V, zero).
% A step without call facts reads the same off its variants: its parent motion a zero constant (parent rest:
% lowering's _from_rest and _rest forms).
variant(C, parent, rest) :- closure(C, (twist_outward; acc_outward; world_twist)), arg(C, parent, P), at_rest(P).

% ---------------------------------------------------------------- joint motion (position.lp)
% A revolute joint whose angle is an input takes cos and sin computed up front (trig); a continuous
% joint's q holds them (its elements 0, 1); otherwise the kernel takes the coordinate itself.
angle_op(joint_pose; pose_joint; inertia_through_joint).
angle_input(C, J) :- closure(C, Op), angle_op(Op), variant(C, kind, revolute), not variant(C, coords, cos_sin),
                     arg(C, q, q(J)), input(q(J)).
trig(J) :- angle_input(C, J), needed_closure(C).
% motion(C, M, Cos, Sin): closure C moves by a revolute joint given cos and sin (M = revolute_cs).
motion(C, revolute_cs, cq(J), sq(J)) :- angle_input(C, J).
motion(C, revolute_cs, e(Q, 0), e(Q, 1)) :- closure(C, Op), angle_op(Op), variant(C, coords, cos_sin), arg(C, q, Q).
csign(C, Sn, Sn) :- motion(C, _, _, Sn), jsign(C, 1).
csign(C, Sn, neg(Sn)) :- motion(C, _, _, Sn), jsign(C, -1).
jmk(C, F, Kn) :- motion(C, M, _, _), jaxis(C, Ax), joint_kernel(F, M, Ax, Kn).

% motion_pose(C, T): closure C writes its joint's pose X = offset . J(q) to the argument term T: a joint
% pose to its output, an inertia moved through the joint (centroidal.lp) to a temporary pose of its block.
motion_pose(C, v(Out)) :- closure(C, joint_pose), arg(C, out, Out).
motion_pose(C, tmp(x)) :- closure(C, inertia_through_joint).
call(C, 1, Kn, (v(X), Cs, S, T)) :- motion_pose(C, T), not variant(C, offset, identity),
        motion(C, _, Cs, Sn), csign(C, Sn, S), jmk(C, pose_compose, Kn), arg(C, offset, X).
call(C, 1, Kn, (Cs, S, T)) :- motion_pose(C, T), variant(C, offset, identity),
        motion(C, _, Cs, Sn), csign(C, Sn, S), jmk(C, joint_pose, Kn).
moved(C) :- motion(C, _, _, _).
call(C, 1, Kn, (v(X), Q, T)) :- motion_pose(C, T), not variant(C, offset, identity), not moved(C),
        jv(C, q, Q), jk(C, pose_compose, Kn), arg(C, offset, X).
call(C, 1, Kn, (Q, T)) :- motion_pose(C, T), variant(C, offset, identity), not moved(C),
        jv(C, q, Q), jk(C, joint_pose, Kn).
% then the child's inertia moved to the parent's through X: parent += X* child X^-1
call(C, 2, dyn2b_inertia_to_parent_acc, (tmp(x), v(Ch), v(P))) :- closure(C, inertia_through_joint), jaxis(C, _),
        arg(C, child, Ch), arg(C, parent, P).

% pose_joint: out = parent . offset . J(q) along a chain (position.lp): the constant offset composed first,
% then the joint's motion in place (the pose_compose_<joint> kernels allow out = in); without an offset the
% motion applies to the parent pose itself.
motion_from(C, 1, P) :- closure(C, pose_joint), variant(C, offset, identity), arg(C, parent, P).
motion_from(C, 2, Out) :- closure(C, pose_joint), not variant(C, offset, identity), arg(C, out, Out).
call(C, 1, dyn2b_pose_compose, (v(P), v(X), v(Out))) :- closure(C, pose_joint), not variant(C, offset, identity),
        jaxis(C, _), arg(C, parent, P), arg(C, offset, X), arg(C, out, Out).
call(C, K, Kn, (v(A), Cs, S, v(Out))) :- motion_from(C, K, A), motion(C, _, Cs, Sn), csign(C, Sn, S),
        jmk(C, pose_compose, Kn), arg(C, out, Out).
call(C, K, Kn, (v(A), Q, v(Out))) :- motion_from(C, K, A), not moved(C), jv(C, q, Q), jk(C, pose_compose, Kn),
        arg(C, out, Out).

% ---------------------------------------------------------------- velocity, acceleration
% A segment moving from rest reads no parent motion: its motion starts from zero.
outward(C) :- closure(C, (twist_outward; acc_outward)), jaxis(C, _).
call(C, 1, dyn2b_twist_to_child, (v(X), v(P), v(Out))) :- outward(C), arg(C, rel, X), arg(C, parent, P),
        not at_rest(P), arg(C, out, Out).
call(C, 1, dyn2b_screw_zero, (v(Out),)) :- outward(C), arg(C, parent, P), at_rest(P), arg(C, out, Out).
call(C, 2, Kn, (Qd, v(Out))) :- closure(C, twist_outward), jv(C, qd, Qd), jk(C, twist_add, Kn), arg(C, out, Out).
call(C, 2, Kn, (Qdd, v(Out))) :- closure(C, acc_outward), jv(C, qdd, Qdd), jk(C, twist_add, Kn),
        arg(C, out, Out).
call(C, 3, Kn, (v(T), Qd, v(Out))) :- closure(C, acc_outward), arg(C, twist, T), jv(C, qd, Qd),
        jk(C, acc_add_joint_bias, Kn), arg(C, out, Out).
call(C, 1, dyn2b_twist_to_child, (v(X), v(T), v(Out))) :- closure(C, twist_to_frame), arg(C, offset, X),
        arg(C, twist, T), arg(C, out, Out).

% ---------------------------------------------------------------- forces (force.lp)
call(C, 1, dyn2b_rnea_body_wrench, (v(I), v(T), v(A), v(Out))) :- closure(C, body_wrench), arg(C, inertia, I),
        arg(C, twist, T), arg(C, acc, A), arg(C, out, Out).
call(C, 1, dyn2b_wrench_to_parent_acc, (v(X), v(Ch), v(P))) :- closure(C, wrench_to_parent), arg(C, rel, X),
        arg(C, child, Ch), arg(C, parent, P).
% tau = S^T f: a scalar for a joint of one DoF, written for a free flyer's and a spherical joint's slices
call(C, 1, Kn, (v(W),)) :- closure(C, joint_torque), jaxis(C, Ax), Ax != none, jk(C, joint_torque, Kn),
        arg(C, wrench, W).
ret(C, 1, Out, S) :- closure(C, joint_torque), jaxis(C, Ax), Ax != none, jsign(C, S), arg(C, out, Out0),
        place(Out0, Out).
call(C, 1, Kn, (v(W), v(Out))) :- closure(C, joint_torque), jaxis(C, none), jk(C, joint_torque, Kn),
        arg(C, wrench, W), arg(C, out, Out).

% ---------------------------------------------------------------- articulated bodies (articulated.lp)
call(C, 1, dyn2b_abi_from_rbi, (v(I), v(Ia))) :- closure(C, aba_init), jaxis(C, _), arg(C, inertia, I),
        arg(C, ia, Ia).
% part_step(Op, P, K): closure kind Op computes part P from its step K: ABA's steps (articulated.lp) and
% the halves articulated_inertia=cached splits them into (policy_articulated_inertia.lp) call the same
% kernels. bias: pA of the rigid body and the bias acceleration c (three steps); d: D = S^T IA S into the
% block's D (one DoF); u: S^T pA, for u = tau - S^T pA (one DoF).
part_step(aba_init, bias, 2). part_step(aba_init_bias, bias, 1).
part_step(aba_project, d, 1). part_step(aba_factor, d, 1).
part_step(aba_project, u, 2). part_step(aba_project_u, u, 1).
call(C, K, dyn2b_aba_bias_init, (v(I), v(T), n(0), v(Pa))) :- closure(C, Op), part_step(Op, bias, K),
        jaxis(C, _), arg(C, inertia, I), arg(C, twist, T), arg(C, pa, Pa).
call(C, K + 1, dyn2b_screw_zero, (v(B),)) :- closure(C, Op), part_step(Op, bias, K), jaxis(C, _),
        arg(C, bias, B).
call(C, K + 2, Kn, (v(T), Qd, v(B))) :- closure(C, Op), part_step(Op, bias, K), arg(C, twist, T),
        jv(C, qd, Qd), jk(C, acc_add_joint_bias, Kn), arg(C, bias, B).
call(C, K, Kn, (v(Ia), v(U), tmp(d))) :- closure(C, Op), part_step(Op, d, K), jaxis(C, Ax), Ax != none,
        jk(C, aba_project, Kn), arg(C, ia, Ia), arg(C, u_vec, U).
call(C, K, Kn, (v(Pa),)) :- closure(C, Op), part_step(Op, u, K), jaxis(C, Ax), Ax != none,
        jk(C, joint_torque, Kn), arg(C, pa, Pa).
call(C, 1, Kn, (v(Ia), v(Pa), v(T), v(D), v(U))) :- closure(C, aba_project), variant(C, kind, free),
        jk(C, aba_project, Kn), arg(C, ia, Ia), arg(C, pa, Pa), arg(C, tau, T), arg(C, dinv, D), arg(C, u_vec, U).
% one DoF (no joint variant): the reduced inertia Ia, then the parent's inertia (and, in ABA, bias force).
% reduction(C, R): step C carries one-DoF segment R's reduced articulated inertia Ia = IA - U U^T / D to its
% parent: ABA's aba_to_parent and M^-1's minv_reduce (minverse.lp), the same two calls.
reduction(aba_to_parent(R), R) :- closure(aba_to_parent(R), _), not variant(aba_to_parent(R), kind, _).
reduction(minv_reduce(R), R) :- closure(minv_reduce(R), _), not seg_free(R), not seg_spherical(R).
% reduce_kernel(C, Kn): reduction C's joint is about or along a principal axis, so Ia's axis row and column
% are zero (U = IA e_k, D = U_k) and kernel Kn writes them so; a general axis takes dyn2b_aba_reduce.
reduce_kernel(C, Kn) :- reduction(C, R), seg_variant(R, kind, K), seg_variant(R, axis, principal(Ax, _)),
        joint_kernel(aba_reduce, K, Ax, Kn).
call(C, 1, Kn, (v(Ia), v(U), v(D), tmp(ia))) :- reduction(C, _), reduce_kernel(C, Kn),
        arg(C, ia, Ia), arg(C, u_vec, U), arg(C, dinv, D).
call(C, 1, dyn2b_aba_reduce, (v(Ia), v(U), v(D), tmp(ia))) :- reduction(C, _), not reduce_kernel(C, _),
        arg(C, ia, Ia), arg(C, u_vec, U), arg(C, dinv, D).
% congruence_kernel(C, Kn): reduction C's rel rotates about its revolute joint's principal axis alone (the
% joint's offset fixes that axis), so Ia is carried to the parent by kernel Kn, which turns each 2x2 block
% by the double angle (it takes cos^2 + sin^2 = 1, which a continuous joint's given cos and sin need not
% satisfy); any other joint takes the general dyn2b_abi_to_parent_acc.
congruence_kernel(C, Kn) :- reduction(C, R), seg_variant(R, kind, revolute), seg_variant(R, axis, principal(Ax, _)),
        seg_joint(R, J, P, _), not continuous_joint(J), fixes_axis(P, Ax),
        joint_kernel(abi_to_parent_acc, revolute, Ax, Kn).
% offset_congruence_kernel(C, Kn): otherwise, where the offset's rotation is a signed permutation, Kn turns
% Ia about the joint's axis by the double angle of its cos and sin, then carries it through the constant
% offset, whose products by 0 and +-1 the scalar form drops.
offset_congruence_kernel(C, Kn) :- reduction(C, R), seg_variant(R, kind, revolute),
        seg_variant(R, axis, principal(Ax, _)), seg_joint(R, J, P, _), not continuous_joint(J),
        not fixes_axis(P, Ax), permuted(P), motion(joint_pose(R), revolute_cs, _, _),
        joint_kernel(abi_to_parent_acc, revolute_cs, Ax, Kn).
call(C, 2, Kn, (v(X), tmp(ia), v(Pia))) :- congruence_kernel(C, Kn), arg(C, rel, X), arg(C, parent_ia, Pia).
call(C, 2, Kn, (v(Xo), Cs, S, tmp(ia), v(Pia))) :- offset_congruence_kernel(C, Kn), reduction(C, R),
        arg(joint_pose(R), offset, Xo), motion(joint_pose(R), _, Cs, Sn), csign(joint_pose(R), Sn, S),
        arg(C, parent_ia, Pia).
call(C, 2, dyn2b_abi_to_parent_acc, (v(X), tmp(ia), v(Pia))) :- reduction(C, _), not congruence_kernel(C, _),
        not offset_congruence_kernel(C, _), arg(C, rel, X), arg(C, parent_ia, Pia).
call(C, 3, dyn2b_aba_bias_to_parent, (v(X), v(Pa), tmp(ia), v(B), v(U), mul(v(Us), v(D)), v(Ppa))) :-
        closure(C, aba_to_parent), not variant(C, kind, _), arg(C, rel, X), arg(C, pa, Pa), arg(C, bias, B),
        arg(C, u_vec, U), arg(C, u, Us), arg(C, dinv, D), arg(C, parent_pa, Ppa).
call(C, 1, dyn2b_aba_accel_from_parent, (v(X), v(P), v(B), v(Out))) :- closure(C, aba_accel),
        jaxis(C, Ax), Ax != none, arg(C, rel, X), arg(C, parent, P), arg(C, bias, B), arg(C, out, Out).
call(C, 2, dyn2b_aba_qdd, (v(U), v(Us), v(D), v(Out))) :- closure(C, aba_accel), jaxis(C, Ax), Ax != none,
        arg(C, u_vec, U), arg(C, u, Us), arg(C, dinv, D), arg(C, out, Out).
ret(C, 2, Qdd, S) :- closure(C, aba_accel), jaxis(C, Ax), Ax != none, jsign(C, S), arg(C, qdd, Qdd0),
        place(Qdd0, Qdd).
call(C, 3, Kn, (Qdd, v(Out))) :- closure(C, aba_accel), jaxis(C, Ax), Ax != none, jv(C, qdd, Qdd),
        jk(C, twist_add, Kn), arg(C, out, Out).
call(C, 1, Kn, (v(X), v(P), v(B), v(D), v(U), v(Out), v(Qdd))) :- closure(C, aba_accel), variant(C, kind, free),
        jk(C, aba_accel, Kn), arg(C, rel, X), arg(C, parent, P), arg(C, bias, B), arg(C, dinv, D),
        free_u(C, U), arg(C, out, Out), arg(C, qdd, Qdd).
free_u(C, U) :- closure(C, aba_accel), arg(C, u, U).
free_u(C, U) :- closure(C, aba_accel), arg(C, u_vec, U), not has_u(C).
has_u(C) :- closure(C, aba_accel), arg(C, u, _).

% ---------------------------------------------------------------- joint-space inertia (composite.lp)
call(C, 1, dyn2b_zero_n, (n(N), v(Out))) :- closure(C, zero_array), variant(C, n, N), arg(C, out, Out).
call(C, 1, dyn2b_inertia_copy, (v(I), v(Out))) :- closure(C, inertia_copy), arg(C, in, I), arg(C, out, Out).
call(C, 1, dyn2b_inertia_to_parent_acc, (v(X), v(Ch), v(P))) :- closure(C, inertia_to_parent), arg(C, rel, X),
        arg(C, child, Ch), arg(C, parent, P).
% F = IA S, negated when the joint's coordinate runs against the axis
call(C, 1, Kn, (v(I), v(Out))) :- closure(C, inertia_column), jk(C, inertia_column, Kn), arg(C, inertia, I),
        arg(C, out, Out).
call(C, 2, dyn2b_screw_negate, (v(Out),)) :- closure(C, inertia_column), jaxis(C, Ax), Ax != none,
        jsign(C, -1), arg(C, out, Out).
% an entry of one DoF: S^T F, into both triangles (the diagonal once)
call(C, 1, Kn, (v(F),)) :- closure(C, mass_entry), one_dof_entry(C), jk(C, joint_torque, Kn), arg(C, force, F).
ret(C, 1, Out, S) :- closure(C, mass_entry), one_dof_entry(C), jsign(C, S), arg(C, (out; out_sym), Out0),
        place(Out0, Out).
one_dof_entry(C) :- closure(C, mass_entry), jaxis(C, Ax), Ax != none, not variant(C, n, _).
% a free flyer's or a spherical joint's entries: R's n column forces against its subspace, a block of
% entries into both triangles from its place (rows the stride apart), a diagonal block once
block_entry(C, v(F), addr(e(V, I)), n(S)) :- closure(C, mass_entry), variant(C, kind, (free; spherical)),
        arg(C, force, F), arg(C, out, elem(V, I)), variant(C, stride, S).
block_sym(C, addr(e(V, I))) :- closure(C, mass_entry), arg(C, out_sym, elem(V, I)).
call(C, 1, dyn2b_mass_block_free, (F, O, S)) :- block_entry(C, F, O, S), variant(C, kind, free), variant(C, once, _).
call(C, 1, dyn2b_mass_entry_free, (F, O, Os, S)) :- block_entry(C, F, O, S), variant(C, kind, free),
        not variant(C, once, _), not variant(C, n, _), block_sym(C, Os).
call(C, 1, dyn2b_mass_entries_free, (n(N), F, O, Os, S)) :- block_entry(C, F, O, S), variant(C, kind, free),
        not variant(C, once, _), variant(C, n, N), block_sym(C, Os).
call(C, 1, dyn2b_mass_block_spherical, (F, O, S)) :- block_entry(C, F, O, S), variant(C, kind, spherical),
        variant(C, once, _).
call(C, 1, dyn2b_mass_entries_spherical, (n(N), F, O, Os, S)) :- block_entry(C, F, O, S),
        variant(C, kind, spherical), not variant(C, once, _), variant(C, n, N), block_sym(C, Os).
call(C, 1, dyn2b_mass_entries_spherical, (n(1), F, O, Os, S)) :- block_entry(C, F, O, S),
        variant(C, kind, spherical), not variant(C, once, _), not variant(C, n, _), block_sym(C, Os).
% a column force moved to the parent through the joint's rel
call(C, 1, dyn2b_wrench_to_parent, (v(X), v(I), v(Out))) :- closure(C, wrench_move), not variant(C, n, _),
        arg(C, rel, X), arg(C, in, I), arg(C, out, Out).

% ---------------------------------------------------------------- centre of mass, momentum (com.lp, centroidal.lp)
% a segment's mass and first moment (m, m c) in root axes, summed up the tree; then c = (sum m c) / m
call(C, 1, dyn2b_com_segment, (v(P), v(I), v(Out))) :- closure(C, com_segment), arg(C, pose, P),
        arg(C, inertia, I), arg(C, out, Out).
call(C, 1, dyn2b_com_add, (v(Ch), v(P))) :- closure(C, com_to_parent), arg(C, child, Ch), arg(C, parent, P).
call(C, 1, dyn2b_com_total, (ptr(v(S)), ptr(v(Com)), ptr(v(M)))) :- closure(C, com_total), arg(C, sum, S),
        arg(C, com, Com), arg(C, mass, M).
% a joint's columns of the CoM Jacobian from its place in the row, rows the stride apart: one column, a
% joint's n side by side, a free flyer's six
com_cols(C, Col, S, M, addr(e(V, I)), n(St)) :- closure(C, com_column), arg(C, col, Col), arg(C, sum, S),
        arg(C, mass, M), arg(C, out, elem(V, I)), variant(C, stride, St).
call(C, 1, dyn2b_com_column, (v(Col), v(S), v(M), O, St)) :- com_cols(C, Col, S, M, O, St),
        not variant(C, kind, free), not variant(C, n, _).
call(C, 1, dyn2b_com_columns_n, (n(N), v(Col), v(S), v(M), O, St)) :- com_cols(C, Col, S, M, O, St),
        variant(C, n, N).
call(C, 1, Kn, (v(Col), v(S), v(M), O, St)) :- com_cols(C, Col, S, M, O, St), variant(C, kind, free),
        jk(C, com_columns, Kn).
% h = sum of A_i qd_i over the joints (A_i: a joint's n momentum columns in root axes), h_G about the CoM
call(C, 1, dyn2b_momentum_acc, (n(N), ptr(v(G)), ptr(v(Qd)), ptr(v(Out)))) :- closure(C, momentum_acc),
        variant(C, n, N), arg(C, cols, G), arg(C, qd, Qd), arg(C, out, Out).
call(C, 1, dyn2b_centroidal_momentum, (ptr(v(H)), ptr(v(Com)), ptr(v(Out)))) :- closure(C, centroidal_momentum),
        arg(C, momentum, H), arg(C, com, Com), arg(C, out, Out).
% the centroidal momentum matrix's columns of a joint: A_i moved to the CoM, from its place in the row
call(C, 1, dyn2b_centroidal_cols, (n(N), ptr(v(G)), ptr(v(Com)), ptr(e(V, I)), n(St))) :-
        closure(C, centroidal_cols), variant(C, n, N), arg(C, cols, G), arg(C, com, Com), arg(C, out, elem(V, I)),
        variant(C, stride, St).
% a joint's momentum columns: I S in its segment's axes (into the block's f_), moved to the root's axes
call(C, 1, Kn, (v(I), tmp(f))) :- closure(C, momentum_cols_local), jaxis(C, _), jk(C, inertia_column, Kn),
        arg(C, inertia, I).
call(C, 2, dyn2b_wrenches_to_parent, (n(N), n(S), v(P), tmp(f), v(Out))) :- closure(C, momentum_cols_local),
        jaxis(C, _), variant(C, n, N), jsign(C, S), arg(C, pose, P), arg(C, out, Out).

% ---------------------------------------------------------------- whole-body sweeps in root axes
% (world.lp, coriolis.lp, centroidal.lp, energy.lp): kernels over a joint's n columns that take every
% argument by its address
% pointer_arg(C, R, T): argument R of closure C as an address
pointer_arg(C, R, ptr(T)) :- arg(C, R, A), place(A, T), closure(C, Op), pointer_op(Op).
pointer_op(world_twist; world_dcols; inertia_to_world; body_in_world; inertia_add; variation_add; inertia_cols;
           variation_cols; coriolis_cols; coriolis_entries_up; coriolis_entries_down; momentum_rate_acc;
           inertia_com; centroidal_dcols; kinetic_energy; potential_energy; energy_sum).
% a joint's twist in root axes: its parent's plus its columns times qd (from rest: the columns alone);
% the columns' rates v x S; a body's inertia in root axes and its rate v x* I - I v x
call(C, 1, dyn2b_world_twist, (n(N), P, S, Qd, O)) :- closure(C, world_twist), not variant(C, parent, rest),
        variant(C, n, N), pointer_arg(C, parent, P), pointer_arg(C, col, S), pointer_arg(C, qd, Qd),
        pointer_arg(C, out, O).
call(C, 1, dyn2b_world_twist_rest, (n(N), S, Qd, O)) :- closure(C, world_twist), variant(C, parent, rest),
        variant(C, n, N), pointer_arg(C, col, S), pointer_arg(C, qd, Qd), pointer_arg(C, out, O).
call(C, 1, dyn2b_world_dcols, (n(N), T, S, O)) :- closure(C, world_dcols), variant(C, n, N), pointer_arg(C, twist, T),
        pointer_arg(C, col, S), pointer_arg(C, out, O).
call(C, 1, dyn2b_inertia_to_world, (P, I, O)) :- closure(C, inertia_to_world), pointer_arg(C, pose, P),
        pointer_arg(C, inertia, I), pointer_arg(C, out, O).
call(C, 1, dyn2b_body_in_world, (P, I, T, O, Ov)) :- closure(C, body_in_world), pointer_arg(C, pose, P),
        pointer_arg(C, inertia, I), pointer_arg(C, twist, T), pointer_arg(C, out, O),
        pointer_arg(C, out_variation, Ov).
% composite inertias and their rates summed up the tree (the parent accumulates)
call(C, 1, dyn2b_inertia_add, (Ch, P, P)) :- closure(C, inertia_add), pointer_arg(C, child, Ch),
        pointer_arg(C, parent, P).
call(C, 1, dyn2b_variation_add, (Ch, P)) :- closure(C, variation_add), pointer_arg(C, child, Ch),
        pointer_arg(C, parent, P).
% F = I S, and its rate; Coriolis: the columns of B and B^T, then the matrix's entries up and down the tree
call(C, 1, dyn2b_inertia_cols, (n(N), I, S, O)) :- closure(C, inertia_cols), variant(C, n, N),
        pointer_arg(C, inertia, I), pointer_arg(C, col, S), pointer_arg(C, out, O).
call(C, 1, dyn2b_variation_cols, (n(N), I, B, S, Sd, O)) :- closure(C, variation_cols), variant(C, n, N),
        pointer_arg(C, inertia, I), pointer_arg(C, variation, B), pointer_arg(C, col, S), pointer_arg(C, dcol, Sd),
        pointer_arg(C, out, O).
call(C, 1, dyn2b_coriolis_cols, (n(N), I, B, S, Sd, O, Ot)) :- closure(C, coriolis_cols), variant(C, n, N),
        pointer_arg(C, inertia, I), pointer_arg(C, variation, B), pointer_arg(C, col, S), pointer_arg(C, dcol, Sd),
        pointer_arg(C, out, O), pointer_arg(C, out_t, Ot).
call(C, 1, dyn2b_coriolis_entries_up, (n(N), n(M), S, F, O, n(St))) :- closure(C, coriolis_entries_up),
        variant(C, n, N), variant(C, m, M), pointer_arg(C, col, S), pointer_arg(C, force, F), pointer_arg(C, out, O),
        variant(C, stride, St).
call(C, 1, dyn2b_coriolis_entries_down, (n(N), n(M), F, Ft, S, Sd, O, n(St))) :- closure(C, coriolis_entries_down),
        variant(C, n, N), variant(C, m, M), pointer_arg(C, cols, F), pointer_arg(C, tcols, Ft),
        pointer_arg(C, col, S), pointer_arg(C, dcol, Sd), pointer_arg(C, out, O), variant(C, stride, St).
% the centroidal momentum's rate: dh = sum A qdd + dA qd; the CoM and mass of the composite inertia; the
% rate of the centroidal momentum matrix's columns
call(C, 1, dyn2b_momentum_rate_acc, (n(N), A, Ad, Qd, Qdd, O)) :- closure(C, momentum_rate_acc), variant(C, n, N),
        pointer_arg(C, cols, A), pointer_arg(C, dcols, Ad), pointer_arg(C, qd, Qd), pointer_arg(C, qdd, Qdd),
        pointer_arg(C, out, O).
call(C, 1, dyn2b_inertia_com, (I, Com, M)) :- closure(C, inertia_com), pointer_arg(C, inertia, I),
        pointer_arg(C, com, Com), pointer_arg(C, mass, M).
call(C, 1, dyn2b_centroidal_dcols, (n(N), Ad, A, Com, H, M, O, n(St))) :- closure(C, centroidal_dcols),
        variant(C, n, N), pointer_arg(C, dcols, Ad), pointer_arg(C, cols, A), pointer_arg(C, com, Com),
        pointer_arg(C, momentum, H), pointer_arg(C, mass, M), pointer_arg(C, out, O), variant(C, stride, St).
% energies: 1/2 v^T I v and -m g^T c summed over the bodies, then their sum
call(C, 1, dyn2b_kinetic_energy_acc, (I, T, O)) :- closure(C, kinetic_energy), pointer_arg(C, inertia, I),
        pointer_arg(C, twist, T), pointer_arg(C, out, O).
call(C, 1, dyn2b_potential_energy_acc, (P, I, G, O)) :- closure(C, potential_energy), pointer_arg(C, pose, P),
        pointer_arg(C, inertia, I), pointer_arg(C, gravity, G), pointer_arg(C, out, O).
call(C, 1, dyn2b_energy_sum, (K, P, O)) :- closure(C, energy_sum), pointer_arg(C, kinetic, K),
        pointer_arg(C, potential, P), pointer_arg(C, out, O).

% ---------------------------------------------------------------- derivatives in root axes (derivatives_world.lp)
% the body terms in root axes; a joint's column seeds (from the root: no parent twist), the column wrenches,
% the entries of dtau/dq and dtau/dqd, the composites up the tree; a joint of n > 1 DoF takes the _n
% kernels over its n columns (blocks of rows x cols entries, rows the stride apart)
call(C, 1, dyn2b_world_body, (v(P), v(I), v(T), v(A), v(Ov), v(Oa), v(Y), v(B), v(W))) :- closure(C, world_body),
        arg(C, pose, P), arg(C, inertia, I), arg(C, twist, T), arg(C, acc, A), arg(C, ov, Ov), arg(C, oa, Oa),
        arg(C, yc, Y), arg(C, bc, B), arg(C, wrench, W).
single_column(C) :- closure(C, (world_seed; world_force)), not variant(C, n, _).
call(C, 1, dyn2b_world_seed, (v(S), v(Pv), v(Pa), v(Ov), v(Dv), v(Da), v(Dav))) :- closure(C, world_seed),
        single_column(C), not variant(C, deriv, rest), arg(C, col, S), arg(C, parent_ov, Pv), arg(C, parent_oa, Pa),
        arg(C, ov, Ov), arg(C, dv, Dv), arg(C, da, Da), arg(C, dav, Dav).
call(C, 1, dyn2b_world_seed_n, (n(N), v(S), v(Pv), v(Pa), v(Ov), v(Dv), v(Da), v(Dav))) :- closure(C, world_seed),
        variant(C, n, N), not variant(C, deriv, rest), arg(C, col, S), arg(C, parent_ov, Pv),
        arg(C, parent_oa, Pa), arg(C, ov, Ov), arg(C, dv, Dv), arg(C, da, Da), arg(C, dav, Dav).
call(C, 1, dyn2b_world_seed_rest, (v(S), v(Pa), v(Ov), v(Dv), v(Da), v(Dav))) :- closure(C, world_seed),
        single_column(C), variant(C, deriv, rest), arg(C, col, S), arg(C, parent_oa, Pa), arg(C, ov, Ov),
        arg(C, dv, Dv), arg(C, da, Da), arg(C, dav, Dav).
call(C, 1, dyn2b_world_seed_rest_n, (n(N), v(S), v(Pa), v(Ov), v(Dv), v(Da), v(Dav))) :- closure(C, world_seed),
        variant(C, n, N), variant(C, deriv, rest), arg(C, col, S), arg(C, parent_oa, Pa), arg(C, ov, Ov),
        arg(C, dv, Dv), arg(C, da, Da), arg(C, dav, Dav).
force_args(C, v(S), v(Y), v(B), v(W), v(Dv), v(Da), v(Dav), v(Fq), v(Fv), v(Fa), v(Bj)) :- closure(C, world_force),
        arg(C, col, S), arg(C, yc, Y), arg(C, bc, B), arg(C, wrench, W), arg(C, dv, Dv), arg(C, da, Da),
        arg(C, dav, Dav), arg(C, dfq, Fq), arg(C, dfv, Fv), arg(C, fa, Fa), arg(C, bj, Bj).
call(C, 1, dyn2b_world_force, (S, Y, B, W, Dv, Da, Dav, Fq, Fv, Fa, Bj)) :- single_column(C),
        force_args(C, S, Y, B, W, Dv, Da, Dav, Fq, Fv, Fa, Bj).
call(C, 1, dyn2b_world_force_n, (n(N), S, Y, B, W, Dv, Da, Dav, Fq, Fv, Fa, Bj)) :- variant(C, n, N),
        force_args(C, S, Y, B, W, Dv, Da, Dav, Fq, Fv, Fa, Bj).
one_entry(C) :- closure(C, (world_entry_up; world_entry_down)), not variant(C, rows, _).
entry_out(C, addr(O), addr(Ov)) :- closure(C, (world_entry_up; world_entry_down)), arg(C, out, O0), place(O0, O),
        arg(C, out_v, Ov0), place(Ov0, Ov).
call(C, 1, dyn2b_world_entry_up, (v(S), v(Fq), v(Fv), O, Ov)) :- closure(C, world_entry_up), one_entry(C),
        arg(C, col, S), arg(C, dfq, Fq), arg(C, dfv, Fv), entry_out(C, O, Ov).
call(C, 1, dyn2b_world_entry_up_n, (n(R), n(K), v(S), v(Fq), v(Fv), O, Ov, n(St))) :- closure(C, world_entry_up),
        variant(C, rows, R), variant(C, cols, K), not variant(C, deriv, self), arg(C, col, S), arg(C, dfq, Fq),
        arg(C, dfv, Fv), entry_out(C, O, Ov), variant(C, stride, St).
call(C, 1, dyn2b_world_entry_self_n, (n(R), v(S), v(Fq), v(Fv), v(W), O, Ov, n(St))) :- closure(C, world_entry_up),
        variant(C, rows, R), variant(C, deriv, self), arg(C, col, S), arg(C, dfq, Fq), arg(C, dfv, Fv),
        arg(C, wrench, W), entry_out(C, O, Ov), variant(C, stride, St).
call(C, 1, dyn2b_world_entry_down, (v(Fa), v(Bj), v(S), v(Dv), v(Da), v(Dav), O, Ov)) :-
        closure(C, world_entry_down), one_entry(C), arg(C, fa, Fa), arg(C, bj, Bj), arg(C, col, S), arg(C, dv, Dv),
        arg(C, da, Da), arg(C, dav, Dav), entry_out(C, O, Ov).
call(C, 1, dyn2b_world_entry_down_n, (n(R), n(K), v(Fa), v(Bj), v(S), v(Dv), v(Da), v(Dav), O, Ov, n(St))) :-
        closure(C, world_entry_down), variant(C, rows, R), variant(C, cols, K), arg(C, fa, Fa), arg(C, bj, Bj),
        arg(C, col, S), arg(C, dv, Dv), arg(C, da, Da), arg(C, dav, Dav), entry_out(C, O, Ov), variant(C, stride, St).
call(C, 1, dyn2b_world_composite_up, (v(Y), v(B), v(W), v(Py), v(Pb), v(Pw))) :- closure(C, world_composite_up),
        arg(C, yc, Y), arg(C, bc, B), arg(C, wrench, W), arg(C, parent_yc, Py), arg(C, parent_bc, Pb),
        arg(C, parent_wrench, Pw).

% ---------------------------------------------------------------- M^-1 on unit torques (minverse.lp)
% S along a principal axis, sgn e_k, is passed as k and sgn to the _e kernels (variants e_index, e_sign);
% 0 is a null array (the root's parent, no column force) or a zero scalar
s_axis(C, K, Sg) :- variant(C, e_index, K), variant(C, e_sign, Sg).
s_dense(C) :- closure(C, (minv_project; minv_u; minv_row_top; minv_row; minv_row_cross)), not variant(C, e_index, _).
call(C, 1, dyn2b_abi_from_rbi, (v(I), v(Ia))) :- closure(C, minv_init), arg(C, inertia, I), arg(C, ia, Ia).
% D = S^T IA S into the block's D (its inverse the block's last statement), U = IA S
call(C, 1, dyn2b_aba_project, (v(Ia), v(S), v(U), tmp(d))) :- closure(C, minv_project), s_dense(C),
        arg(C, ia, Ia), arg(C, subspace, S), arg(C, u_vec, U).
call(C, 1, dyn2b_minv_project_e, (v(Ia), n(K), n(Sg), v(U), tmp(d))) :- closure(C, minv_project), s_axis(C, K, Sg),
        arg(C, ia, Ia), arg(C, u_vec, U).
% mu = -Dinv S^T F for a column strictly below
call(C, 1, dyn2b_minv_u, (v(S), v(D), v(F))) :- closure(C, minv_u), s_dense(C), arg(C, subspace, S),
        arg(C, dinv, D), arg(C, force, F).
call(C, 1, dyn2b_minv_u_e, (n(K), n(Sg), v(D), v(F))) :- closure(C, minv_u), s_axis(C, K, Sg), arg(C, dinv, D),
        arg(C, force, F).
ret(C, 1, Out, 1) :- closure(C, minv_u), arg(C, out, Out0), place(Out0, Out).
% Fp += X* (F + U mu), the segment's own column without F
call(C, 1, dyn2b_minv_column_to_parent, (v(X), v(F), v(U), v(Mu), v(Out))) :- closure(C, minv_up),
        arg(C, rel, X), arg(C, force, F), arg(C, u_vec, U), arg(C, mu, Mu), arg(C, out, Out).
call(C, 1, dyn2b_minv_column_to_parent, (v(X), n(0), v(U), v(Mu), v(Out))) :- closure(C, minv_up_unit),
        arg(C, rel, X), arg(C, u_vec, U), arg(C, mu, Mu), arg(C, out, Out).
% the row entry outward: a = X a_parent (the top segment: none), mu -= Dinv U^T a, then a += S mu
row_args(C, v(X), v(P), v(U), v(D), v(Mu)) :- closure(C, minv_row), arg(C, rel, X), arg(C, parent, P),
        arg(C, u_vec, U), arg(C, dinv, D), arg(C, mu, Mu).
row_args(C, v(X), v(P), v(U), v(D), n(0)) :- closure(C, minv_row_cross), arg(C, rel, X), arg(C, parent, P),
        arg(C, u_vec, U), arg(C, dinv, D).
row_args(C, n(0), n(0), n(0), n(0), v(Mu)) :- closure(C, minv_row_top), arg(C, mu, Mu).
call(C, 1, dyn2b_minv_row, (X, P, v(S), U, D, Mu, v(A))) :- row_args(C, X, P, U, D, Mu), s_dense(C),
        arg(C, subspace, S), arg(C, acc, A).
call(C, 1, dyn2b_minv_row_e, (X, P, n(K), n(Sg), U, D, Mu, v(A))) :- row_args(C, X, P, U, D, Mu), s_axis(C, K, Sg),
        arg(C, acc, A).
ret(C, 1, Out, 1) :- row_args(C, _, _, _, _, _), arg(C, out, Out0), place(Out0, Out).
% products and inverses of n x n matrices (the derivatives of ABA: -M^-1 dtau)
call(C, 1, dyn2b_mat_neg_mul, (n(M), v(A), v(B), v(Out))) :- closure(C, mat_neg_mul), variant(C, m, M),
        arg(C, a, A), arg(C, b, B), arg(C, out, Out).
call(C, 1, dyn2b_spd_inverse, (n(M), v(In), v(W), v(Out))) :- closure(C, spd_inverse), variant(C, m, M),
        arg(C, in, In), arg(C, work, W), arg(C, out, Out).

% ---------------------------------------------------------------- rates of frame motion (jacobian_dot.lp,
% frame_derivatives.lp): kernels over a joint's n columns
% ra(C, R, T): argument R of rate closure C as the kernels take it: a parent the root holds at rest is a
% null array (0), a joint's rates qd, qdd an address, an element (a block's first entry) its address
rate_op(root_twist; root_acc; column_rates; jacobian_dot_column; frame_velocity_derivative;
        frame_acceleration_derivative).
rate_parent(parent; parent_twist; parent_acc).
rate_joint(qd; qdd).
rest_parent(C, R) :- closure(C, Op), rate_op(Op), arg(C, R, P), rate_parent(R), at_rest(P).
ra(C, R, n(0)) :- rest_parent(C, R).
ra(C, R, ptr(v(V))) :- closure(C, Op), rate_op(Op), arg(C, R, V), rate_joint(R).
ra(C, R, addr(e(V, I))) :- closure(C, Op), rate_op(Op), arg(C, R, elem(V, I)).
ra(C, R, v(V)) :- closure(C, Op), rate_op(Op), arg(C, R, V), not elem_term(V), not rate_joint(R),
        not rest_parent(C, R).
% a joint's twist and acceleration in root axes: the parent's plus S qd (and S qdd + dS qd); dS = v x S
call(C, 1, dyn2b_root_twist_n, (n(N), P, S, Qd, O)) :- closure(C, root_twist), variant(C, n, N), ra(C, parent, P),
        ra(C, col, S), ra(C, qd, Qd), ra(C, out, O).
call(C, 1, dyn2b_root_acc_n, (n(N), P, S, Sd, Qd, Qdd, O)) :- closure(C, root_acc), variant(C, n, N),
        ra(C, parent, P), ra(C, col, S), ra(C, rate, Sd), ra(C, qd, Qd), ra(C, qdd, Qdd), ra(C, out, O).
call(C, 1, dyn2b_column_rates_n, (n(N), T, S, O)) :- closure(C, column_rates), variant(C, n, N), ra(C, twist, T),
        ra(C, col, S), ra(C, out, O).
% a frame's Jacobian rate by the reference its columns are in, from a joint's place in the row
call(C, 1, dyn2b_jacobian_dot_world, (n(N), Sd, O, n(St))) :- closure(C, jacobian_dot_column),
        variant(C, reference, world), variant(C, n, N), ra(C, rate, Sd), ra(C, out, O), variant(C, stride, St).
call(C, 1, dyn2b_jacobian_dot_local_world_aligned, (n(N), S, Sd, P, Vf, O, n(St))) :-
        closure(C, jacobian_dot_column), variant(C, reference, local_world_aligned), variant(C, n, N),
        ra(C, col, S), ra(C, rate, Sd), ra(C, pose, P), ra(C, frame_twist, Vf), ra(C, out, O), variant(C, stride, St).
call(C, 1, dyn2b_jacobian_dot_local, (n(N), S, T, Vf, P, O, n(St))) :- closure(C, jacobian_dot_column),
        variant(C, reference, local), variant(C, n, N), ra(C, col, S), ra(C, twist, T), ra(C, frame_twist, Vf),
        ra(C, pose, P), ra(C, out, O), variant(C, stride, St).
% a frame's classical acceleration (the spatial one plus w x v), in its own axes or the root's, through the
% frame's offset from its segment where it has one
classical_kernel(local, none, dyn2b_classical_acceleration_local).
classical_kernel(local, offset, dyn2b_classical_acceleration_local_offset).
classical_kernel(local_world_aligned, none, dyn2b_classical_acceleration_local_world_aligned).
classical_kernel(local_world_aligned, offset, dyn2b_classical_acceleration_local_world_aligned_offset).
classical_call(C, Kn) :- closure(C, classical_acceleration), variant(C, reference, R), arg(C, offset, _),
        classical_kernel(R, offset, Kn).
classical_call(C, Kn) :- closure(C, classical_acceleration), variant(C, reference, R), not arg(C, offset, _),
        classical_kernel(R, none, Kn).
call(C, 1, Kn, (v(T), v(A), v(O))) :- classical_call(C, Kn), variant(C, reference, local), not arg(C, offset, _),
        arg(C, twist, T), arg(C, acc, A), arg(C, out, O).
call(C, 1, Kn, (v(X), v(T), v(A), v(O))) :- classical_call(C, Kn), variant(C, reference, local), arg(C, offset, X),
        arg(C, twist, T), arg(C, acc, A), arg(C, out, O).
call(C, 1, Kn, (v(P), v(T), v(A), v(O))) :- classical_call(C, Kn), variant(C, reference, local_world_aligned),
        not arg(C, offset, _), arg(C, pose, P), arg(C, twist, T), arg(C, acc, A), arg(C, out, O).
call(C, 1, Kn, (v(P), v(X), v(T), v(A), v(O))) :- classical_call(C, Kn), variant(C, reference, local_world_aligned),
        arg(C, offset, X), arg(C, pose, P), arg(C, twist, T), arg(C, acc, A), arg(C, out, O).
% a frame's velocity and acceleration derivatives (dv/dq, dv/dqd; da/dq, da/dqd, da/dqdd) of a joint's columns
call(C, 1, dyn2b_frame_velocity_derivatives_world, (n(N), S, Vp, Vf, Dq, Dv, n(St))) :-
        closure(C, frame_velocity_derivative), variant(C, reference, world), variant(C, n, N), ra(C, col, S),
        ra(C, parent_twist, Vp), ra(C, frame_twist, Vf), ra(C, dv_dq, Dq), ra(C, dv_dv, Dv), variant(C, stride, St).
call(C, 1, dyn2b_frame_velocity_derivatives_local, (n(N), S, Vp, P, Dq, Dv, n(St))) :-
        closure(C, frame_velocity_derivative), variant(C, reference, local), variant(C, n, N), ra(C, col, S),
        ra(C, parent_twist, Vp), ra(C, pose, P), ra(C, dv_dq, Dq), ra(C, dv_dv, Dv), variant(C, stride, St).
acc_args(C, (S, Vp, Ap, T, Vf, Af), (Vq, Aq, Av, Aa)) :- closure(C, frame_acceleration_derivative), ra(C, col, S),
        ra(C, parent_twist, Vp), ra(C, parent_acc, Ap), ra(C, twist, T), ra(C, frame_twist, Vf),
        ra(C, frame_acc, Af), ra(C, dv_dq, Vq), ra(C, da_dq, Aq), ra(C, da_dv, Av), ra(C, da_da, Aa).
call(C, 1, dyn2b_frame_acceleration_derivatives_world, (n(N), S, Vp, Ap, T, Vf, Af, Vq, Aq, Av, Aa, n(St))) :-
        acc_args(C, (S, Vp, Ap, T, Vf, Af), (Vq, Aq, Av, Aa)), variant(C, reference, world), variant(C, n, N),
        variant(C, stride, St).
call(C, 1, dyn2b_frame_acceleration_derivatives_local, (n(N), S, Vp, Ap, T, Vf, Af, P, Vq, Aq, Av, Aa, n(St))) :-
        acc_args(C, (S, Vp, Ap, T, Vf, Af), (Vq, Aq, Av, Aa)), variant(C, reference, local), variant(C, n, N),
        ra(C, pose, P), variant(C, stride, St).

% ---------------------------------------------------------------- impulses at contacts (impulse.lp)
% The kernels walk the joint-space tree (dof_tree: each DoF's parent DoF) from a contact's tip, the last
% DoF of its joint, to the root: L^T L = M factored along it, the contact's rows Y = L^-T J^T, the blocks
% of the contact matrix Y1^T Y2 (a diagonal block once), the rows' velocity, the impulse back to qd.
% unrolled_tree: a tree of at most 128 DoF is walked at synthesis instead, each step's loops unrolled
% over the tree's known pattern (impulse_tree.lp's statements, no call facts): the run-time walk, one dependent
% load per step, cost more than the products it saves at Solo-12's sizes (bench/run.py solo12-ff-impulse);
% above that the kernels are called, their code not growing with the tree.
unrolled_tree :- nv(N), N <= 128.
tip_dof(C, n(S + D - 1)) :- closure(C, Op), impulse_op(Op), variant(C, tip, J), idx_v(J, S), joint_dof(J, _, D).
impulse_op(contact_rows; contact_velocity; contact_block; contact_back).
impulse_call(C) :- closure(C, (ltl_factor; contact_rows; contact_velocity; contact_block; contact_back;
        contact_after)), not unrolled_tree.
call(C, 1, dyn2b_ltl_factor, (n(N), ptr(v(T)), ptr(v(M)), ptr(v(L)))) :- closure(C, ltl_factor), impulse_call(C),
        variant(C, n, N),
        arg(C, tree, T), arg(C, in, M), arg(C, out, L).
call(C, 1, dyn2b_contact_rows, (n(R), n(N), ptr(v(T)), Tip, ptr(v(L)), ptr(v(J)), ptr(v(Y)))) :-
        closure(C, contact_rows), impulse_call(C), variant(C, rows, R), variant(C, n, N), arg(C, tree, T),
        tip_dof(C, Tip), arg(C, factor, L), arg(C, jacobian, J), arg(C, out, Y).
call(C, 1, dyn2b_contact_velocity, (n(R), n(N), ptr(v(T)), Tip, ptr(v(J)), ptr(v(Qd)), ptr(v(E)), ptr(O))) :-
        closure(C, contact_velocity), impulse_call(C), variant(C, rows, R), variant(C, n, N), arg(C, tree, T),
        tip_dof(C, Tip), arg(C, jacobian, J), arg(C, qd, Qd), arg(C, r, E), arg(C, out, O0), place(O0, O).
block_args(C, (n(R), n(K), n(N), ptr(v(T)), Tip, ptr(v(Y1)), ptr(v(Y2)), ptr(O))) :- closure(C, contact_block),
        impulse_call(C),
        variant(C, rows, R), variant(C, cols, K), variant(C, n, N), arg(C, tree, T), tip_dof(C, Tip),
        arg(C, rows_of, Y1), arg(C, cols_of, Y2), arg(C, out, O0), place(O0, O).
call(C, 1, dyn2b_contact_block, (R, K, N, T, Tip, Y1, Y2, O, ptr(Os), n(S))) :-
        block_args(C, (R, K, N, T, Tip, Y1, Y2, O)), arg(C, out_sym, Os0), place(Os0, Os), variant(C, stride, S).
call(C, 1, dyn2b_contact_block, (R, K, N, T, Tip, Y1, Y2, O, n(0), n(S))) :-
        block_args(C, (R, K, N, T, Tip, Y1, Y2, O)), not arg(C, out_sym, _), variant(C, stride, S).
call(C, 1, dyn2b_contact_back, (n(R), n(N), ptr(v(T)), Tip, ptr(v(Y)), ptr(P), ptr(v(O)))) :-
        closure(C, contact_back), impulse_call(C), variant(C, rows, R), variant(C, n, N), arg(C, tree, T),
        tip_dof(C, Tip), arg(C, rows_of, Y), arg(C, impulse, P0), place(P0, P), arg(C, out, O).
call(C, 1, dyn2b_contact_after, (n(N), ptr(v(T)), ptr(v(L)), ptr(v(P)), ptr(v(Qd)), ptr(v(E)), ptr(v(O)))) :-
        closure(C, contact_after), impulse_call(C), variant(C, n, N), arg(C, tree, T), arg(C, factor, L),
        arg(C, impulse, P), arg(C, qd, Qd), arg(C, r, E), arg(C, out, O).

% ---------------------------------------------------------------- motion drivers (drivers.lp, external.lp)
% sd = S^T f of a driver's force at a joint (a free flyer's: f itself; a spherical joint's: its three)
call(C, 1, Kn, (v(W),)) :- closure(C, joint_project), jaxis(C, Ax), Ax != none, jk(C, joint_torque, Kn),
        arg(C, wrench, W).
ret(C, 1, Out, 1) :- closure(C, joint_project), jaxis(C, Ax), Ax != none, arg(C, out, Out0), place(Out0, Out).
call(C, 1, dyn2b_screw_copy, (v(W), v(Out))) :- closure(C, joint_project), variant(C, kind, free),
        arg(C, wrench, W), arg(C, out, Out).
call(C, 1, dyn2b_joint_torque_spherical, (v(W), v(Out))) :- closure(C, joint_project), variant(C, kind, spherical),
        arg(C, wrench, W), arg(C, out, Out).
% the driver's force carried to the parent: X* (f - U D^-1 sd), through the block's t; nothing passes a
% free flyer (its six DoF take the whole force)
one_dof_driver(C) :- closure(C, driver_to_parent), not variant(C, kind, free), not variant(C, kind, spherical).
call(C, 1, dyn2b_screw_copy, (v(W), tmp(t))) :- one_dof_driver(C), arg(C, wrench, W).
call(C, 2, dyn2b_screw_scale_add, (neg(mul(v(Sd), v(D))), v(U), tmp(t))) :- one_dof_driver(C), arg(C, sd, Sd),
        arg(C, dinv, D), arg(C, u_vec, U).
call(C, 3, dyn2b_wrench_to_parent, (v(X), tmp(t), v(Out))) :- one_dof_driver(C), arg(C, rel, X), arg(C, out, Out).
call(C, 1, dyn2b_screw_zero, (v(Out),)) :- closure(C, driver_to_parent), variant(C, kind, free), arg(C, out, Out).
call(C, 1, dyn2b_driver_to_parent_spherical, (v(X), v(W), v(Sd), v(U), v(D), v(Out))) :-
        closure(C, driver_to_parent), variant(C, kind, spherical), arg(C, rel, X), arg(C, wrench, W),
        arg(C, sd, Sd), arg(C, u_vec, U), arg(C, dinv, D), arg(C, out, Out).
% an external wrench given [linear; angular] at a frame: its halves swapped, moved to the segment's frame
call(C, 1, dyn2b_screw_swap, (v(I), v(Out))) :- closure(C, wrench_from_interface), not arg(C, offset, _),
        arg(C, in, I), arg(C, out, Out).
call(C, 1, dyn2b_screw_swap, (v(I), tmp(t))) :- closure(C, wrench_from_interface), arg(C, offset, _), arg(C, in, I).
call(C, 2, dyn2b_wrench_to_parent, (v(X), tmp(t), v(Out))) :- closure(C, wrench_from_interface),
        arg(C, offset, X), arg(C, out, Out).

% place(A, T): the argument term of an IR argument (an element of an array: e(V, I)).
place(elem(V, I), e(V, I)) :- arg(_, _, elem(V, I)).
place(V, v(V)) :- arg(_, _, V), not elem_term(V).
elem_term(elem(V, I)) :- arg(_, _, elem(V, I)).

% ---------------------------------------------------------------- poses and columns (position.lp, columns.lp)
% a . b; the root's identity a composed with b is a copy of b
call(C, 1, dyn2b_pose_compose, (v(A), v(B), v(Out))) :- closure(C, pose_compose), arg(C, a, A), arg(C, b, B),
        arg(C, out, Out), not constant(A, identity).
call(C, 1, dyn2b_copy_n, (n(12), v(B), v(Out))) :- closure(C, pose_compose), arg(C, a, A), constant(A, identity),
        arg(C, b, B), arg(C, out, Out).
% a joint's column S in root axes (through its pose), negated when its coordinate runs against the axis
call(C, 1, Kn, (v(P), v(Out))) :- closure(C, joint_column), jk(C, joint_column, Kn), arg(C, pose, P),
        arg(C, out, Out).
call(C, 2, dyn2b_screw_negate, (v(Out),)) :- closure(C, joint_column), jaxis(C, Ax), Ax != none, jsign(C, -1),
        arg(C, out, Out).

% ---------------------------------------------------------------- Jacobians (jacobian.lp), the interface
% a joint's columns into the frame's Jacobian, in the reference's axes: one column, a joint's n side by
% side, a free flyer's six; from the joint's place in the row, rows the stride apart
column_kernel(one, world, dyn2b_jacobian_column_world).
column_kernel(one, local, dyn2b_jacobian_column_local).
column_kernel(one, local_world_aligned, dyn2b_jacobian_column_local_world_aligned).
column_kernel(free, world, dyn2b_jacobian_columns_free_world).
column_kernel(free, local, dyn2b_jacobian_columns_free_local).
column_kernel(free, local_world_aligned, dyn2b_jacobian_columns_free_local_world_aligned).
column_kernel(n, world, dyn2b_jacobian_columns_n_world).
column_kernel(n, local, dyn2b_jacobian_columns_n_local).
column_kernel(n, local_world_aligned, dyn2b_jacobian_columns_n_local_world_aligned).
columns(C, free) :- closure(C, jacobian_column), variant(C, kind, free).
columns(C, n) :- closure(C, jacobian_column), variant(C, n, _), not variant(C, kind, free).
columns(C, one) :- closure(C, jacobian_column), not variant(C, kind, free), not variant(C, n, _).
jac_cols(C, F, Kn, v(Col), addr(e(V, I)), n(S)) :- columns(C, F), variant(C, reference, R), column_kernel(F, R, Kn),
        arg(C, col, Col), arg(C, out, elem(V, I)), variant(C, stride, S).
call(C, 1, Kn, (Col, O, S)) :- jac_cols(C, F, Kn, Col, O, S), F != n, variant(C, reference, world).
call(C, 1, Kn, (Col, v(P), O, S)) :- jac_cols(C, F, Kn, Col, O, S), F != n, not variant(C, reference, world),
        arg(C, pose, P).
call(C, 1, Kn, (n(N), Col, O, S)) :- jac_cols(C, n, Kn, Col, O, S), variant(C, n, N), variant(C, reference, world).
call(C, 1, Kn, (n(N), Col, v(P), O, S)) :- jac_cols(C, n, Kn, Col, O, S), variant(C, n, N),
        not variant(C, reference, world), arg(C, pose, P).
% the interface's 6-vectors are Pinocchio's [linear; angular]: the halves swapped (interface.lp)
call(C, 1, dyn2b_screw_swap, (v(I), v(Out))) :- closure(C, screw_swap), arg(C, in, I), arg(C, out, Out).
% an n x n matrix cleared (derivatives.lp)
call(C, 1, dyn2b_zero_n, (n(M * M), v(Out))) :- closure(C, zero_matrix), variant(C, m, M), arg(C, out, Out).

% ---------------------------------------------------------------- loop checks (loops.lp, grasps.lp)
% A cut joint's misalignment about its axis and gap (the kernel takes the axis, principal or not, as a
% vector: call_axis); a grasp's by its kind (weld, point contact).
grasp_check_kernel(weld, dyn2b_loop_error_weld).
grasp_check_kernel(point_contact, dyn2b_loop_error_point_contact).
call(C, 1, Kn, (v(W), v(O), v(Out))) :- closure(C, loop_error), not variant(C, grasp, _),
        variant(C, kind, K), joint_kernel(loop_error, K, general, Kn), arg(C, wrt, W), arg(C, of, O), arg(C, out, Out).
call(C, 1, Kn, (v(W), v(O), v(Out))) :- closure(C, loop_error), variant(C, grasp, G), grasp_check_kernel(G, Kn),
        arg(C, wrt, W), arg(C, of, O), arg(C, out, Out).

% ---------------------------------------------------------------- the regressor (regressor.lp)
% Y's body block A(v, a), carried to the supporting joints' segments, and each joint's rows S^T A (a one-DoF
% joint's ten entries signed along its kernel's axis; a joint of several DoF's rows, stride apart).
call(C, 1, dyn2b_body_regressor, (v(T), v(A), v(Out))) :- closure(C, body_regressor),
        arg(C, twist, T), arg(C, acc, A), arg(C, out, Out).
call(C, 1, dyn2b_regressor_to_parent, (v(X), v(Ch), v(Out))) :- closure(C, regressor_to_parent),
        arg(C, rel, X), arg(C, child, Ch), arg(C, out, Out).
call(C, 1, Kn, (v(A), n(S), ptr(e(Y, I)))) :- closure(C, regressor_row), jaxis(C, Ax), Ax != none, jsign(C, S),
        jk(C, regressor_row, Kn), arg(C, cols, A), arg(C, out, elem(Y, I)).
call(C, 1, Kn, (v(A), ptr(e(Y, I)), n(St))) :- closure(C, regressor_row), jaxis(C, none), variant(C, stride, St),
        jk(C, regressor_rows, Kn), arg(C, cols, A), arg(C, out, elem(Y, I)).

% ---------------------------------------------------------------- articulated_inertia=cached
% (policy_articulated_inertia.lp) ABA's steps split along the line between what q alone determines and
% the rest: the same kernels as the unsplit steps (the bias, d and u parts: part_step above).
call(C, 1, dyn2b_abi_from_rbi, (v(I), v(Ia))) :- closure(C, aba_init_ia), arg(C, inertia, I), arg(C, ia, Ia).
% a free joint: the Cholesky factor of its 6 x 6 D, then u = tau - S^T pA
call(C, 1, dyn2b_aba_factor_free, (v(Ia), v(D))) :- closure(C, aba_factor), variant(C, kind, free),
        arg(C, ia, Ia), arg(C, dinv, D).
call(C, 1, dyn2b_aba_project_u_free, (v(Pa), v(T), v(U))) :- closure(C, aba_project_u), variant(C, kind, free),
        arg(C, pa, Pa), arg(C, tau, T), arg(C, u, U).
call(C, 1, dyn2b_aba_reduce, (v(Ia), v(U), v(D), v(R))) :- closure(C, aba_ia_to_parent),
        arg(C, ia, Ia), arg(C, u_vec, U), arg(C, dinv, D), arg(C, ia_red, R).
call(C, 2, dyn2b_abi_to_parent_acc, (v(X), v(R), v(P))) :- closure(C, aba_ia_to_parent),
        arg(C, rel, X), arg(C, ia_red, R), arg(C, parent_ia, P).
call(C, 1, dyn2b_aba_bias_to_parent, (v(X), v(Pa), v(R), v(B), v(U), mul(v(Us), v(D)), v(Ppa))) :-
        closure(C, aba_pa_to_parent), arg(C, rel, X), arg(C, pa, Pa), arg(C, ia_red, R), arg(C, bias, B),
        arg(C, u_vec, U), arg(C, u, Us), arg(C, dinv, D), arg(C, parent_pa, Ppa).
