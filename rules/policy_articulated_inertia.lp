% policy_articulated_inertia.lp -- articulated_inertia: recomputed | cached (ABA, hybrid dynamics).
%
% The articulated-body inertia depends on q alone; the bias force on qd and tau (articulated.lp):
%   IA(R) = I(R);  U = IA S;  D = S^T U;  Ia = IA - U U^T / D;  IA(Rp) += X* Ia X^-1      (q only)
%   pA(R) = twist x* I twist;  u = tau - S^T pA;  pA(Rp) += X* (pA + Ia c + U u / D)     (qd, tau)
%   recomputed (default): articulated.lp's closures, which compute both in one sweep.
%   cached: the same sweeps with each closure split in two along that line, so that stages.lp puts
%           the inertias, U, 1/D and Ia in <fn>_update(q, cache) (Schneider and Bruyninckx 2019: the
%           inertia changes little between neighbouring configurations and may run at a lower rate),
%           and the bias forces and accelerations in <fn>(cache, q, qd, tau, out).

policy_default(articulated_inertia, recomputed).
policy_value(articulated_inertia, recomputed).
policy_value(articulated_inertia, cached).

aba_split :- policy(articulated_inertia, cached).

% The split closures' operators are declared in operators.lp.
split_schedule :- aba_split.

% ia_red(R): the reduced articulated inertia Ia = IA - U U^T / D that R passes to its parent.
var(ia_red(R), articulated_inertia, 36) :- seg_parent(R, Rp), seg_parent(Rp, _), aba_split.

% IA(R) = I(R)
closure(aba_init_ia(R), aba_init_ia) :- seg_parent(R, _), active(articulated), aba_split.
arg(aba_init_ia(R), inertia, inertia(R)) :- closure(aba_init_ia(R), _).
arg(aba_init_ia(R), ia, ia(R)) :- closure(aba_init_ia(R), _).

% pA(R) = twist x* I twist;  c(R) = twist x (S qd)
closure(aba_init_bias(R), aba_init_bias) :- seg_parent(R, _), active(articulated), aba_split.
arg(aba_init_bias(R), inertia, inertia(R)) :- closure(aba_init_bias(R), _).
arg(aba_init_bias(R), twist, twist(R)) :- closure(aba_init_bias(R), _).
arg(aba_init_bias(R), qd, qd(J)) :- closure(aba_init_bias(R), _), seg_joint(R, J, _, _).
arg(aba_init_bias(R), pa, pa(R)) :- closure(aba_init_bias(R), _).
arg(aba_init_bias(R), bias, bias_acc(R)) :- closure(aba_init_bias(R), _).
variant(aba_init_bias(R), V, X) :- closure(aba_init_bias(R), _), seg_variant(R, V, X).

% U = IA S;  1/D
closure(aba_factor(R), aba_factor) :- seg_parent(R, _), active(articulated), aba_split.
arg(aba_factor(R), ia, ia(R)) :- closure(aba_factor(R), _).
arg(aba_factor(R), u_vec, u_vec(R)) :- closure(aba_factor(R), _), not seg_free(R).
arg(aba_factor(R), dinv, dinv(R)) :- closure(aba_factor(R), _).
variant(aba_factor(R), V, X) :- closure(aba_factor(R), _), seg_variant(R, V, X).

% u = tau - S^T pA
closure(aba_project_u(R), aba_project_u) :- seg_parent(R, _), active(articulated), aba_split.
arg(aba_project_u(R), pa, pa(R)) :- closure(aba_project_u(R), _).
arg(aba_project_u(R), tau, tau(J)) :- closure(aba_project_u(R), _), seg_joint(R, J, _, _).
arg(aba_project_u(R), u, u(R)) :- closure(aba_project_u(R), _).
variant(aba_project_u(R), V, X) :- closure(aba_project_u(R), _), seg_variant(R, V, X).

% Ia = IA - U U^T / D;  IA(Rp) += X* Ia X^-1
closure(aba_ia_to_parent(R), aba_ia_to_parent) :- seg_parent(R, Rp), seg_parent(Rp, _), active(articulated), aba_split.
arg(aba_ia_to_parent(R), rel, V) :- closure(aba_ia_to_parent(R), _), rel_of(R, V).
arg(aba_ia_to_parent(R), ia, ia(R)) :- closure(aba_ia_to_parent(R), _).
arg(aba_ia_to_parent(R), u_vec, u_vec(R)) :- closure(aba_ia_to_parent(R), _).
arg(aba_ia_to_parent(R), dinv, dinv(R)) :- closure(aba_ia_to_parent(R), _).
arg(aba_ia_to_parent(R), ia_red, ia_red(R)) :- closure(aba_ia_to_parent(R), _).
arg(aba_ia_to_parent(R), parent_ia, ia(Rp)) :- closure(aba_ia_to_parent(R), _), seg_parent(R, Rp).

% pA(Rp) += X* (pA + Ia c + U u / D)
closure(aba_pa_to_parent(R), aba_pa_to_parent) :- seg_parent(R, Rp), seg_parent(Rp, _), active(articulated), aba_split.
arg(aba_pa_to_parent(R), rel, V) :- closure(aba_pa_to_parent(R), _), rel_of(R, V).
arg(aba_pa_to_parent(R), pa, pa(R)) :- closure(aba_pa_to_parent(R), _).
arg(aba_pa_to_parent(R), ia_red, ia_red(R)) :- closure(aba_pa_to_parent(R), _).
arg(aba_pa_to_parent(R), bias, bias_acc(R)) :- closure(aba_pa_to_parent(R), _).
arg(aba_pa_to_parent(R), u_vec, u_vec(R)) :- closure(aba_pa_to_parent(R), _).
arg(aba_pa_to_parent(R), dinv, dinv(R)) :- closure(aba_pa_to_parent(R), _).
arg(aba_pa_to_parent(R), u, u(R)) :- closure(aba_pa_to_parent(R), _).
arg(aba_pa_to_parent(R), parent_pa, pa(Rp)) :- closure(aba_pa_to_parent(R), _), seg_parent(R, Rp).

% The same places in the sweeps as the closures they split (articulated.lp).
site(aba_init_ia(R), R, outward, 5) :- closure(aba_init_ia(R), _).
site(aba_init_bias(R), R, outward, 6) :- closure(aba_init_bias(R), _).
site(aba_factor(R), R, inward, 1) :- closure(aba_factor(R), _).
site(aba_project_u(R), R, inward, 1) :- closure(aba_project_u(R), _).
site(aba_ia_to_parent(R), R, inward, 2) :- closure(aba_ia_to_parent(R), _).
site(aba_pa_to_parent(R), R, inward, 3) :- closure(aba_pa_to_parent(R), _).

% Hybrid dynamics: the constraint matrix L (q only) and the acceleration energies e (qd, tau, drivers)
% are zeroed by one closure in drivers.lp; split, L is summed at the update and e at the solve.
closure(hd_init_lmat, zero_matrix) :- constraints(_), aba_split.
arg(hd_init_lmat, out, lmat) :- closure(hd_init_lmat, _).
variant(hd_init_lmat, m, M) :- closure(hd_init_lmat, _), constraints(M).
closure(hd_init_evec, zero_vector) :- constraints(_), aba_split.
arg(hd_init_evec, out, evec) :- closure(hd_init_evec, _).
variant(hd_init_evec, m, M) :- closure(hd_init_evec, _), constraints(M).
site(hd_init_lmat, R, outward, 0) :- closure(hd_init_lmat, _), root_site(R).
site(hd_init_evec, R, outward, 0) :- closure(hd_init_evec, _), root_site(R).

% A free flyer (S = identity, D = IA; articulated.lp): the factor is the Cholesky factor of IA in dinv
% (update), u = tau - pA a 6-vector (solve), which its acceleration reads; U = IA is not stored, and
% nothing passes to a parent (a free flyer is the floating base). With drivers the free flyer's split
% is not written: refused, naming the joint.
var(u(R), wrench, 6) :- seg_free(R), aba_split.
arg(aba_accel(R), u, u(R)) :- closure(aba_accel(R), _), seg_free(R), aba_split, not active(drivers).
error(articulated_inertia_unsupported, J, free_flyer) :- aba_split, active(drivers), tree_joint(J), joint_kind(J, free).
