% jacobian_dot.lp -- the time derivative of frame Jacobians, dJ(F)/dt (Pinocchio's
% getFrameJacobianTimeVariation after computeJointJacobiansTimeVariation): 6 x nv, row-major, rows
% [linear (3); angular (3)], in the query's reference (kl:reference, as jacobian.lp's), from the root
% motion of root_motion.lp:
%
%   jdot_support(F, A): the joint moving A supports frame F (F's segment, then its ancestors)
%   column of A in dJ(F), [w; v] = col(A), [dw; dv] = col_rate(A), R = F's segment:
%     world:                [dw; dv]                                     root axes, root origin
%     local_world_aligned:  [dw; dv + dw x p + w x pd]                   root axes, F's origin p, pd its
%                                                                       velocity (from root_twist(R))
%     local:                Ad(pose(F))^-1 ((root_twist(A) - root_twist(R)) xm col(A))     F's axes
% (the rates of jacobian.lp's columns [w; v], [w; v + w x p] and Ad(pose(F))^-1 [w; v]). dJ qd + J qdd
% is F's acceleration in the reference: the spatial acceleration in world and local, the classical
% acceleration of F's origin in local_world_aligned (classical_acceleration.lp).
% Only the supporting joints' columns are written (one frame computes its chain); the others are zero.
% On request (kl:output kl:jacobian, the API's outputs=["J", "dJ"]) the solver gives the frames' Jacobians
% J(F) too (jacobian.lp, in the same reference), as Pinocchio's computeJointJacobiansTimeVariation does.

active(root_motion) :- active(jacobian_dot).

% jdot_of(F): the query's frames (kl:jacobian-of; by default every leaf frame); a robot without degrees
% of freedom has none. jdot_frame(F): their dJ/dt is asked for (by default, or kl:output kl:jacobian_dot).
jdot_of(F) :- wants(_, jacobian, F), seg(F, _), active(jacobian_dot), nv(N), N > 0.
jdot_of(F) :- solver(Q, jacobian_dot), not wants(Q, jacobian, _), leaf(F), seg(F, _), nv(N), N > 0.
named_output(jacobian_dot, jacobian).  named_output(jacobian_dot, jacobian_dot).
names_outputs(Q) :- wants_output(Q, _).
jdot_frame(F) :- jdot_of(F), solver(Q, jacobian_dot), not names_outputs(Q).
jdot_frame(F) :- jdot_of(F), solver(Q, jacobian_dot), wants_output(Q, jacobian_dot).
active(jacobian) :- solver(Q, jacobian_dot), wants_output(Q, jacobian).
jac_frame(F) :- jdot_of(F), solver(Q, jacobian_dot), wants_output(Q, jacobian).
output(jac_dot(F)) :- jdot_frame(F).

% the reference frame, world unless the query names one (jacobian.lp's reference/1)
reference(K) :- jacobian_reference(_, K), active(jacobian_dot).
reference(world) :- active(jacobian_dot), not has_reference.

jdot_support(F, R) :- jdot_frame(F), seg(F, R), seg_parent(R, _).
jdot_support(F, Ap) :- jdot_support(F, A), seg_parent(A, Ap), seg_parent(Ap, _).

var(jac_dot(F), jacobian_dot, 6 * N) :- jdot_frame(F), nv(N).

closure(jdot_zero(F), zero_array) :- jdot_frame(F).
arg(jdot_zero(F), out, jac_dot(F)) :- closure(jdot_zero(F), _).
variant(jdot_zero(F), n, 6 * N) :- closure(jdot_zero(F), _), nv(N).

closure(jdot_entry(F, A), jacobian_dot_column) :- jdot_support(F, A).
arg(jdot_entry(F, A), col, col(A)) :- closure(jdot_entry(F, A), _), reference(K), K != world.
arg(jdot_entry(F, A), rate, col_rate(A)) :- closure(jdot_entry(F, A), _), reference(K), K != local.
arg(jdot_entry(F, A), twist, root_twist(A)) :- closure(jdot_entry(F, A), _), reference(local).
arg(jdot_entry(F, A), frame_twist, root_twist(R)) :- closure(jdot_entry(F, A), _), reference(K), K != world,
                                                    seg(F, R).
arg(jdot_entry(F, A), pose, pose(F)) :- closure(jdot_entry(F, A), _), reference(K), K != world.
arg(jdot_entry(F, A), out, elem(jac_dot(F), col(J))) :- closure(jdot_entry(F, A), _), seg_joint(A, J, _, _),
                                                        not folded(jdot_entry(F, A)).
variant(jdot_entry(F, A), reference, K) :- closure(jdot_entry(F, A), _), reference(K).
variant(jdot_entry(F, A), stride, N) :- closure(jdot_entry(F, A), _), nv(N), not folded(jdot_entry(F, A)).
variant(jdot_entry(F, A), n, D) :- closure(jdot_entry(F, A), _), seg_nv(A, D).

site(jdot_zero(F), R, outward, 0) :- closure(jdot_zero(F), _), root(R), segment_ref(R).
site(jdot_entry(F, A), R, outward, 12) :- closure(jdot_entry(F, A), _), seg(F, R).

role(jacobian_dot_column, col, in).  role(jacobian_dot_column, rate, in).
role(jacobian_dot_column, twist, in). role(jacobian_dot_column, frame_twist, in).
role(jacobian_dot_column, pose, in). role(jacobian_dot_column, out, out).
