% drivers.lp -- hybrid dynamics after Vereshchagin: motion drivers on top of the articulated-body sweeps.
%
% Drivers: external wrenches (a runtime input each, brought to the segment they act on by external.lp),
% Cartesian acceleration constraints from the query and the loop constraints of every cut joint
% (loops.lp). A query constraint K on frame F is one row d of Pinocchio's contact (RigidConstraintModel,
% zero Baumgarte gains): d . a(F) = beta, a(F) the frame's true acceleration in its axes (the spatial
% acceleration; with kl:classical-acceleration the classical one, a + w x v, CONTACT_3D), gravity
% included: the sweeps' accelerations carry the base acceleration a0 = -g (acc(root)), so the system
% is solved for d . a_sweep = rhs = beta + d . X(F) a0 (- d . (w x v), classical). In the sweeps d is
% the unit constraint force cdir(K) = X_{R<-F}^* [d_angular; d_linear] at F's segment R. Feed-forward
% joint torques are ABA's tau input. Every driver instance I (an external wrench, or one side of a
% constraint) is propagated inward on its own (lists, not sums), so every propagated force stays
% related to its driver:
%   d(I, s_I) = its own force;   d(I, Rp) = X_R^-* (d(I, R) - U_R D_R^-1 S^T d(I, R))
% With sd = S^T d (in the joint's +axis coordinate, see articulated.lp):
%   ut(R)   = u(R) + sum of sd(I, R) over the external wrenches I at R          (known forces)
%   e(K)    = sum over K's instances I of [ d(I, root) . acc(root)
%                                           + sum over R of d.c - sd D^-1 U.c + sd D^-1 ut(R) ]
%   L(K,K') = sum over R, instances I of K and I' of K' at R of sd(I, R) D^-1 sd(I', R)
%   L nu = rhs - e      rhs as above (query constraints) or the joint's velocity-product term (loops)
%   final:  uc(R) = ut(R) + sum of sd(I, R) nu(K) over constraint instances I of K at R; ABA's final
%           sweep uses uc (or ut without constraints).
% At a free flyer (seg_free, S the identity) sd, ut and uc are 6-vectors (screw order), sd = d, and
% U = D = IA: a driver's force does not pass on (d(I, Rp) = 0), e += d^T IA^-1 ut, L += d1^T IA^-1 d2;
% its closures carry the free kind as a variant.
% With policy drivers: eager (policy_drivers.lp) an external wrench enters its segment's bias force at
% the outward sweep instead, and is no instance here.
% The solve is Cholesky (LAPACK dposv) for query constraints and grasps, minimum-norm least squares
% (dgelss) when a joint closes a loop: a planar loop in 3D names more constraint directions than it
% removes (loops.lp redundant_loops).

% hd_driver(K, Kind, F, R): query driver K acts on frame F of segment R.
hd_driver(K, Kind, F, R) :- driver(_, K, Kind, F), seg(F, R), active(drivers).
error(driver_frame, K, F) :- driver(_, K, _, F), not seg(F, _).
error(driver_fixed, K, F) :- driver(_, K, acceleration_constraint, F), seg(F, R), root(R).
error(driver_unsupported, K, S) :- driver(Q, K, acceleration_constraint, _), solver(Q, S), S != hd.
% hybrid dynamics without a driver is ABA: the query must say what to add
has_driver(Q) :- driver(Q, _, _, _).
error(hd_without_drivers, Q, none) :- solver(Q, hd), not has_driver(Q), not has_loops.

% constraint(K): K is solved for; rhs_kind(K, beta | loop).
constraint(K) :- hd_driver(K, acceleration_constraint, _, _).
constraint(K) :- loop_constraint(K, _, _, _).
rhs_kind(K, beta) :- hd_driver(K, acceleration_constraint, _, _).
% classical(K): query constraint K is on the classical acceleration of its frame's origin (CONTACT_3D)
classical(K) :- classical_constraint(K), hd_driver(K, acceleration_constraint, _, _).
rhs_kind(K, loop) :- loop_constraint(K, _, _, _).

% instance(I, Kind, R, V, K): driver instance I acts on segment R with force variable V, for driver K.
instance(K, external, R, fseg(K), K) :- hd_driver(K, external_wrench, _, R), seg_parent(R, _),
                                        not drivers_eager.   % policy_drivers.lp
instance(K, constraint, R, cdir(K), K) :- hd_driver(K, acceleration_constraint, _, R).
instance(side(K, of), constraint, Ro, cdir(K), K) :- loop_constraint(K, J, _, _), cut_segments(J, Ro, _).
instance(side(K, wrt), constraint, Rw, cdir_wrt(K), K) :- loop_constraint(K, J, _, _), cut_segments(J, _, Rw).
external(I) :- instance(I, external, _, _, _).
of_constraint(I, K) :- instance(I, constraint, _, _, K).

% drv_at(I, R): instance I's force reaches segment R (its own segment and every ancestor segment).
drv_at(I, R) :- instance(I, _, R, _, _).
drv_at(I, Rp) :- drv_at(I, R), seg_parent(R, Rp).

% drv_force(I, R, V): the variable holding instance I's force at segment R.
drv_force(I, R, V) :- instance(I, _, R, V, _).
drv_force(I, R, d(I, R)) :- drv_at(I, R), not instance(I, _, R, _, _).

% list_size(R, N) / list_index(R, I, X): the forces propagated into segment R form one preallocated
% list of N wrenches (6 N doubles, an array of the generated code); instance I's is entry X.
in_list(I, R) :- drv_force(I, R, d(I, R)).
list_size(R, N) :- in_list(_, R), N = #count{ I : in_list(I, R) }.
list_index(R, I, X) :- in_list(I, R), X = #count{ I2 : in_list(I2, R), I2 < I }.
var_in_list(d(I, R), list(R), X) :- list_index(R, I, X).
var(list(R), wrench_list, 6 * N) :- list_size(R, N).

% cindex(K, X): constraint K is row/column X of the constraint-space system of size M;
% bindex(K, X): a query constraint's acceleration energy is beta[X].
cindex(K, X) :- constraint(K), X = #count{ K2 : constraint(K2), K2 < K }.
constraints(M) :- M = #count{ K : constraint(K) }, M > 0.
bindex(K, X) :- rhs_kind(K, beta), X = #count{ K2 : rhs_kind(K2, beta), K2 < K }.
betas(M) :- M = #count{ K : rhs_kind(K, beta) }, M > 0.

var(cdir(K), wrench, 6) :- constraint(K).
constant(cdir(K), constraint_direction(K, F)) :- hd_driver(K, acceleration_constraint, F, _).
% a classical constraint's direction in its frame's own axes, [d_angular; d_linear]
var(cdir_local(K), wrench, 6) :- classical(K).
constant(cdir_local(K), constraint_direction_local(K)) :- classical(K).
var(d(I, R), wrench, 6) :- drv_force(I, R, d(I, R)).
var(sd(I, R), scalar, N) :- drv_at(I, R), seg_parent(R, _), seg_nv(R, N).
var(ut(R), scalar, N) :- seg_parent(R, _), active(drivers), seg_nv(R, N).
var(uc(R), scalar, N) :- seg_parent(R, _), constraints(_), seg_nv(R, N).
var(lmat, constraint_matrix, M * M) :- constraints(M).
var(evec, acceleration_energy, M) :- constraints(M).
var(rhs, acceleration_energy, M) :- constraints(M).
var(beta, acceleration_energy, M) :- betas(M).
var(nu, constraint_force, M) :- constraints(M).

% ut(R) starts from ABA's u(R) and collects the known driver forces.
closure(u_total(R), copy_scalar) :- seg_parent(R, _), active(drivers).
arg(u_total(R), in, u(R)) :- closure(u_total(R), _), not seg_free(R).
arg(u_total(R), in, u_vec(R)) :- closure(u_total(R), _), seg_free(R).
arg(u_total(R), out, ut(R)) :- closure(u_total(R), _).

closure(driver_project(I, R), joint_project) :- drv_at(I, R), seg_parent(R, _).
arg(driver_project(I, R), wrench, V) :- closure(driver_project(I, R), _), drv_force(I, R, V).
arg(driver_project(I, R), out, sd(I, R)) :- closure(driver_project(I, R), _).
variant(driver_project(I, R), V, X) :- closure(driver_project(I, R), _), seg_variant(R, V, X).

closure(driver_u(I, R), add_scalar) :- external(I), drv_at(I, R), seg_parent(R, _).
arg(driver_u(I, R), in, sd(I, R)) :- closure(driver_u(I, R), _).
arg(driver_u(I, R), out, ut(R)) :- closure(driver_u(I, R), _).

closure(driver_to_parent(I, R), driver_to_parent) :- drv_at(I, R), seg_parent(R, Rp), drv_at(I, Rp).
arg(driver_to_parent(I, R), rel, V) :- closure(driver_to_parent(I, R), _), rel_of(R, V).
arg(driver_to_parent(I, R), wrench, V) :- closure(driver_to_parent(I, R), _), drv_force(I, R, V).
arg(driver_to_parent(I, R), sd, sd(I, R)) :- closure(driver_to_parent(I, R), _).
arg(driver_to_parent(I, R), u_vec, u_vec(R)) :- closure(driver_to_parent(I, R), _).
arg(driver_to_parent(I, R), dinv, dinv(R)) :- closure(driver_to_parent(I, R), _).
arg(driver_to_parent(I, R), out, V) :- closure(driver_to_parent(I, R), _), seg_parent(R, Rp), drv_force(I, Rp, V).

% The constraint-space system: zeroed once, accumulated per segment, solved at the root.
closure(hd_init, zero_system) :- constraints(_), not aba_split.   % split: policy_articulated_inertia.lp
arg(hd_init, lmat, lmat) :- closure(hd_init, _).
arg(hd_init, evec, evec) :- closure(hd_init, _).
variant(hd_init, m, M) :- constraints(M).

closure(energy(I, R), constraint_energy) :- of_constraint(I, _), drv_at(I, R), seg_parent(R, _).
arg(energy(I, R), wrench, V) :- closure(energy(I, R), _), drv_force(I, R, V).
arg(energy(I, R), sd, sd(I, R)) :- closure(energy(I, R), _).
arg(energy(I, R), bias, bias_acc(R)) :- closure(energy(I, R), _).
arg(energy(I, R), u_vec, u_vec(R)) :- closure(energy(I, R), _).
arg(energy(I, R), dinv, dinv(R)) :- closure(energy(I, R), _).
arg(energy(I, R), ut, ut(R)) :- closure(energy(I, R), _).
arg(energy(I, R), out, elem(evec, X)) :- closure(energy(I, R), _), of_constraint(I, K), cindex(K, X).

closure(energy_root(I), constraint_energy_root) :- of_constraint(I, _), drv_at(I, R), root(R).
arg(energy_root(I), wrench, V) :- closure(energy_root(I), _), root(R), drv_force(I, R, V).
arg(energy_root(I), acc, acc(R)) :- closure(energy_root(I), _), root(R).
arg(energy_root(I), out, elem(evec, X)) :- closure(energy_root(I), _), of_constraint(I, K), cindex(K, X).

% coupling(I1, I2, R): instances I1 <= I2 of constraints K1, K2 meet at segment R.
closure(coupling(I1, I2, R), constraint_coupling) :- of_constraint(I1, _), of_constraint(I2, _), I1 <= I2,
                                                      drv_at(I1, R), drv_at(I2, R), seg_parent(R, _).
arg(coupling(I1, I2, R), sd1, sd(I1, R)) :- closure(coupling(I1, I2, R), _).
arg(coupling(I1, I2, R), sd2, sd(I2, R)) :- closure(coupling(I1, I2, R), _).
arg(coupling(I1, I2, R), dinv, dinv(R)) :- closure(coupling(I1, I2, R), _).
arg(coupling(I1, I2, R), out, elem(lmat, X1 * M + X2)) :- closure(coupling(I1, I2, R), _),
    of_constraint(I1, K1), of_constraint(I2, K2), cindex(K1, X1), cindex(K2, X2), constraints(M).
arg(coupling(I1, I2, R), out_sym, elem(lmat, X2 * M + X1)) :- closure(coupling(I1, I2, R), _),
    of_constraint(I1, K1), of_constraint(I2, K2), cindex(K1, X1), cindex(K2, X2), constraints(M).
% An instance with itself adds once; two different instances add to (K1,K2) and (K2,K1) (twice when
% they are the two sides of one loop constraint).
variant(coupling(I, I, R), once, 1) :- closure(coupling(I, I, R), _).

% rhs = beta + d . X(F) a0 (- d . (w x v) when classical): the constraint on the true acceleration.
% Without a base acceleration (no gravity) and spatial, rhs = beta.
rhs_corrected(K) :- rhs_kind(K, beta), has_base_acceleration.
rhs_corrected(K) :- classical(K).
closure(beta_rhs(K), copy_scalar) :- rhs_kind(K, beta), not rhs_corrected(K).
closure(beta_rhs(K), constraint_rhs) :- rhs_corrected(K).
arg(beta_rhs(K), in, elem(beta, X)) :- closure(beta_rhs(K), _), bindex(K, X).
arg(beta_rhs(K), out, elem(rhs, X)) :- closure(beta_rhs(K), _), cindex(K, X).
arg(beta_rhs(K), dir, cdir(K)) :- rhs_corrected(K).
arg(beta_rhs(K), pose, pose(R)) :- rhs_corrected(K), hd_driver(K, _, _, R).
arg(beta_rhs(K), acc, acc(R)) :- rhs_corrected(K), root(R).
arg(beta_rhs(K), local, cdir_local(K)) :- classical(K).
arg(beta_rhs(K), twist, V) :- classical(K), hd_driver(K, _, F, _), frame_twist(F, V).
variant(beta_rhs(K), classical, 1) :- classical(K).
% frame_twist(F, V): the variable holding frame F's twist in its own axes
frame_twist(F, twist(F)) :- segment_ref(F).
frame_twist(F, twist_frame(F)) :- seg(F, R), F != R.

closure(constraint_solve, constraint_solve) :- constraints(_), not explicit_solve_chosen.  % policy_constraint_solve.lp
arg(constraint_solve, lmat, lmat) :- closure(constraint_solve, _).
arg(constraint_solve, evec, evec) :- closure(constraint_solve, _).
arg(constraint_solve, rhs, rhs) :- closure(constraint_solve, _).
arg(constraint_solve, out, nu) :- closure(constraint_solve, _).
variant(constraint_solve, m, M) :- constraints(M).
variant(constraint_solve, method, lstsq) :- constraints(_), redundant_loops.
variant(constraint_solve, method, spd) :- constraints(_), not redundant_loops.

% uc(R): ut(R) plus the constraint forces, once their magnitudes are known.
closure(u_constrained(R), copy_scalar) :- seg_parent(R, _), constraints(_).
arg(u_constrained(R), in, ut(R)) :- closure(u_constrained(R), _).
arg(u_constrained(R), out, uc(R)) :- closure(u_constrained(R), _).

closure(constraint_u(I, R), scale_add_scalar) :- of_constraint(I, _), drv_at(I, R), seg_parent(R, _).
arg(constraint_u(I, R), in, sd(I, R)) :- closure(constraint_u(I, R), _).
arg(constraint_u(I, R), scale, elem(nu, X)) :- closure(constraint_u(I, R), _), of_constraint(I, K), cindex(K, X).
arg(constraint_u(I, R), out, uc(R)) :- closure(constraint_u(I, R), _).

root_site(R) :- root(R).
site(hd_init, R, outward, 0) :- closure(hd_init, _), root_site(R).
site(u_total(R), R, inward, 3) :- closure(u_total(R), _).
site(driver_project(I, R), R, inward, 4) :- closure(driver_project(I, R), _).
site(driver_u(I, R), R, inward, 5) :- closure(driver_u(I, R), _).
site(energy(I, R), R, inward, 6) :- closure(energy(I, R), _).
site(coupling(I1, I2, R), R, inward, 7) :- closure(coupling(I1, I2, R), _).
site(driver_to_parent(I, R), R, inward, 8) :- closure(driver_to_parent(I, R), _).
site(energy_root(I), R, final, 0) :- closure(energy_root(I), _), root_site(R).
site(beta_rhs(K), R, final, 0) :- closure(beta_rhs(K), _), root_site(R).
site(constraint_solve, R, final, 1) :- closure(constraint_solve, _), root_site(R).
site(u_constrained(R), R, final, 2) :- closure(u_constrained(R), _).
site(constraint_u(I, R), R, final, 3) :- closure(constraint_u(I, R), _).

output(nu) :- constraints(_), solver(_, hd).

% The steps at a free flyer's segment work on its 6-vectors (the operators' free variants).
variant(u_total(R), kind, free) :- closure(u_total(R), _), seg_free(R).
variant(driver_u(I, R), kind, free) :- closure(driver_u(I, R), _), seg_free(R).
variant(driver_to_parent(I, R), kind, free) :- closure(driver_to_parent(I, R), _), seg_free(R).
variant(energy(I, R), kind, free) :- closure(energy(I, R), _), seg_free(R).
variant(coupling(I1, I2, R), kind, free) :- closure(coupling(I1, I2, R), _), seg_free(R).
variant(u_constrained(R), kind, free) :- closure(u_constrained(R), _), seg_free(R).
variant(constraint_u(I, R), kind, free) :- closure(constraint_u(I, R), _), seg_free(R).
% At a spherical joint (S = [I3; 0], seg_spherical) sd, ut and uc are 3-vectors, dinv the 3 x 3 D^-1 and
% u_vec U's three columns: d(I, Rp) = X* (d - U D^-1 sd), e += d.c + sd^T D^-1 (ut - U^T c),
% L += sd1^T D^-1 sd2 (articulated.lp's spherical U and D^-1).
variant(u_total(R), kind, spherical) :- closure(u_total(R), _), seg_spherical(R).
variant(driver_u(I, R), kind, spherical) :- closure(driver_u(I, R), _), seg_spherical(R).
variant(driver_to_parent(I, R), kind, spherical) :- closure(driver_to_parent(I, R), _), seg_spherical(R).
variant(energy(I, R), kind, spherical) :- closure(energy(I, R), _), seg_spherical(R).
variant(coupling(I1, I2, R), kind, spherical) :- closure(coupling(I1, I2, R), _), seg_spherical(R).
variant(u_constrained(R), kind, spherical) :- closure(u_constrained(R), _), seg_spherical(R).
variant(constraint_u(I, R), kind, spherical) :- closure(constraint_u(I, R), _), seg_spherical(R).
