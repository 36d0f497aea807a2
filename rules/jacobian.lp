% jacobian.lp -- frame Jacobians: J(F) qd is the twist of frame F w.r.t. the root (Pinocchio's
% getFrameJacobian), 6 x nv, row-major, rows [linear (3); angular (3)] as Pinocchio's.
%
%   jac_support(F, A): the joint moving A supports frame F (F's segment, then its ancestors)
%   column of A in J(F), by the query's reference (kl:reference; Pinocchio's ReferenceFrame):
%     world:                col(A)                                      root axes, root origin
%     local_world_aligned:  [w; v + w x p(F)] of col(A) = [w; v]         root axes, F's origin
%     local:                Ad(pose(F))^-1 col(A)                       F's axes, F's origin
% A free flyer A has six columns from J's column at idx_v(A) on, a spherical joint three (col(A) holds
% them, columns.lp).
% Only the supporting joints' columns are written (demand-driven: one frame computes its chain);
% the others are zero. A mimic follower's column is folded onto its leader's (mimic.lp).

active(columns) :- active(jacobian).

% jac_frame(F): the query asks for F's Jacobian (kl:jacobian-of; by default every leaf frame). A robot
% without degrees of freedom has none (Pinocchio's are 6 x 0; C has no empty arrays).
jac_frame(F) :- wants(_, jacobian, F), seg(F, _), active(jacobian), nv(N), N > 0.
jac_frame(F) :- solver(_, jacobian), not explicit_outputs, leaf(F), seg(F, _), nv(N), N > 0.
output(jac(F)) :- jac_frame(F).

% reference(K): the Jacobians' reference frame, world unless the query names one.
reference(K) :- jacobian_reference(_, K), active(jacobian).
has_reference :- jacobian_reference(_, _).
reference(world) :- active(jacobian), not has_reference.

% jac_of(F): F's Jacobian is computed: the query's frames, and the contact frames of impulse.lp.
jac_of(F) :- jac_frame(F).

jac_support(F, R) :- jac_of(F), seg(F, R), seg_parent(R, _).
jac_support(F, Ap) :- jac_support(F, A), seg_parent(A, Ap), seg_parent(Ap, _).

var(jac(F), jacobian, 6 * N) :- jac_of(F), nv(N).

closure(jac_zero(F), zero_array) :- jac_of(F).
arg(jac_zero(F), out, jac(F)) :- closure(jac_zero(F), _).
variant(jac_zero(F), n, 6 * N) :- closure(jac_zero(F), _), nv(N).

closure(jac_entry(F, A), jacobian_column) :- jac_support(F, A).
arg(jac_entry(F, A), col, col(A)) :- closure(jac_entry(F, A), _).
arg(jac_entry(F, A), pose, pose(F)) :- closure(jac_entry(F, A), _), reference(K), K != world.
arg(jac_entry(F, A), out, elem(jac(F), col(J))) :- closure(jac_entry(F, A), _), seg_joint(A, J, _, _),
                                                   not folded(jac_entry(F, A)).
variant(jac_entry(F, A), reference, K) :- closure(jac_entry(F, A), _), reference(K).
variant(jac_entry(F, A), stride, N) :- closure(jac_entry(F, A), _), nv(N), not folded(jac_entry(F, A)).
variant(jac_entry(F, A), kind, free) :- closure(jac_entry(F, A), _), seg_variant(A, kind, free).
variant(jac_entry(F, A), n, D) :- closure(jac_entry(F, A), _), seg_spherical(A), seg_nv(A, D).

site(jac_zero(F), R, outward, 0) :- closure(jac_zero(F), _), root(R), segment_ref(R).
site(jac_entry(F, A), R, outward, 8) :- closure(jac_entry(F, A), _), seg(F, R).

role(jacobian_column, col, in).      role(jacobian_column, pose, in). role(jacobian_column, out, out).

error(two_references, Q, K) :- jacobian_reference(Q, K), jacobian_reference(Q, K2), K < K2.
