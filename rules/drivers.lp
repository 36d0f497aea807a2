% drivers.lp -- hybrid dynamics after Vereshchagin: motion drivers on top of the articulated-body sweeps.
%
% Drivers (from the query): external wrenches (a runtime input each, in the axes of the segment they act
% on) and Cartesian acceleration constraints (a unit constraint force d, the acceleration energy
% beta = d . acc an input). Feed-forward joint torques are the tau input of ABA.
% Each driver K is propagated inward on its own (lists, not sums): its force at segment R is
%   d(K, s_K) = its own force;   d(K, Rp) = X_R^-* (d(K, R) - U_R D_R^-1 S^T d(K, R))
% so that every propagated force stays related to its driver. With sd = S^T d:
%   ut(R)   = u(R) + sum over external wrenches K at R of sd(K, R)        (known forces)
%   e(K)    = d(K, root) . acc(root) + sum over R of [ d.c - sd D^-1 U.c + sd D^-1 ut(R) ]
%   L(K,K') = sum over R of sd(K, R) D^-1 sd(K', R)
%   L nu = beta - e        (the constraint-space solve, LAPACK)
%   final:  uc(R) = ut(R) + sum over constraints K at R of sd(K, R) nu(K); then ABA's final sweep with
%           uc (or ut when there are no constraints).

% hd_driver(K, Kind, R): driver K of the query acts on segment reference frame R.
hd_driver(K, Kind, R) :- driver(_, K, Kind, R), segment_ref(R), active(drivers).
error(driver_frame, K, F) :- driver(_, K, _, F), not segment_ref(F).
error(driver_unsupported, K, S) :- driver(Q, K, acceleration_constraint, _), solver(Q, S), S != hd.
constraint(K) :- hd_driver(K, acceleration_constraint, _).
external(K) :- hd_driver(K, external_wrench, _).

% drv_at(K, R): driver K's force reaches segment R (its own segment and every ancestor segment).
drv_at(K, R) :- hd_driver(K, _, R).
drv_at(K, Rp) :- drv_at(K, R), seg_parent(R, Rp).

% drv_force(K, R, V): the variable holding driver K's force at segment R.
drv_force(K, R, fext(K)) :- hd_driver(K, external_wrench, R).
drv_force(K, R, cdir(K)) :- hd_driver(K, acceleration_constraint, R).
drv_force(K, R, d(K, R)) :- drv_at(K, R), not hd_driver(K, _, R).

% list_size(R, N) / list_index(R, K, I): the drivers at segment R form a list of N entries; K is entry I.
list_size(R, N) :- drv_at(_, R), N = #count{ K : drv_at(K, R) }.
list_index(R, K, I) :- drv_at(K, R), I = #count{ K2 : drv_at(K2, R), K2 < K }.

% cindex(K, I): constraint K is row/column I of the constraint-space system of size m.
cindex(K, I) :- constraint(K), I = #count{ K2 : constraint(K2), K2 < K }.
constraints(M) :- M = #count{ K : constraint(K) }, M > 0.

var(fext(K), wrench, 6) :- external(K).
var(cdir(K), wrench, 6) :- constraint(K).
constant(cdir(K), constraint_direction(K)) :- constraint(K).
var(d(K, R), wrench, 6) :- drv_force(K, R, d(K, R)).
var(sd(K, R), scalar, 1) :- drv_at(K, R), seg_parent(R, _).
var(ut(R), scalar, 1) :- seg_parent(R, _), active(drivers).
var(uc(R), scalar, 1) :- seg_parent(R, _), constraints(_).
var(lmat, constraint_matrix, M * M) :- constraints(M).
var(evec, acceleration_energy, M) :- constraints(M).
var(beta, acceleration_energy, M) :- constraints(M).
var(nu, constraint_force, M) :- constraints(M).

% ut(R) starts from ABA's u(R) and collects the known driver forces.
closure(u_total(R), copy_scalar) :- seg_parent(R, _), active(drivers).
arg(u_total(R), in, u(R)) :- closure(u_total(R), _).
arg(u_total(R), out, ut(R)) :- closure(u_total(R), _).

closure(driver_project(K, R), joint_project) :- drv_at(K, R), seg_parent(R, _).
arg(driver_project(K, R), wrench, V) :- closure(driver_project(K, R), _), drv_force(K, R, V).
arg(driver_project(K, R), out, sd(K, R)) :- closure(driver_project(K, R), _).
variant(driver_project(K, R), V, X) :- closure(driver_project(K, R), _), seg_variant(R, V, X).

closure(driver_u(K, R), add_scalar) :- external(K), drv_at(K, R), seg_parent(R, _).
arg(driver_u(K, R), in, sd(K, R)) :- closure(driver_u(K, R), _).
arg(driver_u(K, R), out, ut(R)) :- closure(driver_u(K, R), _).

closure(driver_to_parent(K, R), driver_to_parent) :- drv_at(K, R), seg_parent(R, Rp), drv_at(K, Rp).
arg(driver_to_parent(K, R), rel, rel(R)) :- closure(driver_to_parent(K, R), _).
arg(driver_to_parent(K, R), wrench, V) :- closure(driver_to_parent(K, R), _), drv_force(K, R, V).
arg(driver_to_parent(K, R), sd, sd(K, R)) :- closure(driver_to_parent(K, R), _).
arg(driver_to_parent(K, R), u_vec, u_vec(R)) :- closure(driver_to_parent(K, R), _).
arg(driver_to_parent(K, R), dinv, dinv(R)) :- closure(driver_to_parent(K, R), _).
arg(driver_to_parent(K, R), out, V) :- closure(driver_to_parent(K, R), _), seg_parent(R, Rp), drv_force(K, Rp, V).

% The constraint-space system: zeroed once, accumulated per segment, solved at the root.
closure(hd_init, zero_system) :- constraints(_).
arg(hd_init, lmat, lmat) :- closure(hd_init, _).
arg(hd_init, evec, evec) :- closure(hd_init, _).
variant(hd_init, m, M) :- constraints(M).

closure(energy(K, R), constraint_energy) :- constraint(K), drv_at(K, R), seg_parent(R, _).
arg(energy(K, R), wrench, V) :- closure(energy(K, R), _), drv_force(K, R, V).
arg(energy(K, R), sd, sd(K, R)) :- closure(energy(K, R), _).
arg(energy(K, R), bias, bias_acc(R)) :- closure(energy(K, R), _).
arg(energy(K, R), u_vec, u_vec(R)) :- closure(energy(K, R), _).
arg(energy(K, R), dinv, dinv(R)) :- closure(energy(K, R), _).
arg(energy(K, R), ut, ut(R)) :- closure(energy(K, R), _).
arg(energy(K, R), out, elem(evec, I)) :- closure(energy(K, R), _), cindex(K, I).

closure(energy_root(K), constraint_energy_root) :- constraint(K), drv_at(K, R), root(R).
arg(energy_root(K), wrench, V) :- closure(energy_root(K), _), root(R), drv_force(K, R, V).
arg(energy_root(K), acc, acc(R)) :- closure(energy_root(K), _), root(R).
arg(energy_root(K), out, elem(evec, I)) :- closure(energy_root(K), _), cindex(K, I).

closure(coupling(K1, K2, R), constraint_coupling) :- constraint(K1), constraint(K2), K1 <= K2,
                                                      drv_at(K1, R), drv_at(K2, R), seg_parent(R, _).
arg(coupling(K1, K2, R), sd1, sd(K1, R)) :- closure(coupling(K1, K2, R), _).
arg(coupling(K1, K2, R), sd2, sd(K2, R)) :- closure(coupling(K1, K2, R), _).
arg(coupling(K1, K2, R), dinv, dinv(R)) :- closure(coupling(K1, K2, R), _).
arg(coupling(K1, K2, R), out, elem(lmat, I1 * M + I2)) :- closure(coupling(K1, K2, R), _),
                                                           cindex(K1, I1), cindex(K2, I2), constraints(M).
arg(coupling(K1, K2, R), out_sym, elem(lmat, I2 * M + I1)) :- closure(coupling(K1, K2, R), _),
                                                               cindex(K1, I1), cindex(K2, I2), constraints(M).

closure(constraint_solve, constraint_solve) :- constraints(_).
arg(constraint_solve, lmat, lmat) :- closure(constraint_solve, _).
arg(constraint_solve, evec, evec) :- closure(constraint_solve, _).
arg(constraint_solve, beta, beta) :- closure(constraint_solve, _).
arg(constraint_solve, out, nu) :- closure(constraint_solve, _).
variant(constraint_solve, m, M) :- constraints(M).

% uc(R): ut(R) plus the constraint forces, once their magnitudes are known.
closure(u_constrained(R), copy_scalar) :- seg_parent(R, _), constraints(_).
arg(u_constrained(R), in, ut(R)) :- closure(u_constrained(R), _).
arg(u_constrained(R), out, uc(R)) :- closure(u_constrained(R), _).

closure(constraint_u(K, R), scale_add_scalar) :- constraint(K), drv_at(K, R), seg_parent(R, _).
arg(constraint_u(K, R), in, sd(K, R)) :- closure(constraint_u(K, R), _).
arg(constraint_u(K, R), scale, elem(nu, I)) :- closure(constraint_u(K, R), _), cindex(K, I).
arg(constraint_u(K, R), out, uc(R)) :- closure(constraint_u(K, R), _).

root_site(R) :- root(R).
site(hd_init, R, outward, 0) :- closure(hd_init, _), root_site(R).
site(u_total(R), R, inward, 3) :- closure(u_total(R), _).
site(driver_project(K, R), R, inward, 4) :- closure(driver_project(K, R), _).
site(driver_u(K, R), R, inward, 5) :- closure(driver_u(K, R), _).
site(energy(K, R), R, inward, 6) :- closure(energy(K, R), _).
site(coupling(K1, K2, R), R, inward, 7) :- closure(coupling(K1, K2, R), _).
site(driver_to_parent(K, R), R, inward, 8) :- closure(driver_to_parent(K, R), _).
site(energy_root(K), R, final, 0) :- closure(energy_root(K), _), root_site(R).
site(constraint_solve, R, final, 1) :- closure(constraint_solve, _), root_site(R).
site(u_constrained(R), R, final, 2) :- closure(u_constrained(R), _).
site(constraint_u(K, R), R, final, 3) :- closure(constraint_u(K, R), _).

output(nu) :- constraints(_), solver(_, hd).
