% articulated.lp -- forward dynamics by the articulated-body algorithm (Featherstone, RBDA Table 7.1).
%
%   outward:  IA(R) = I(R);  pA(R) = twist(R) x* I(R) twist(R);  c(R) = twist(R) x (S qd)
%   inward:   U = IA S;  D = S^T U;  u = tau - S^T pA
%             IA(Rp) += X* (IA - U U^T / D) X^-1;   pA(Rp) += X* (pA + Ia c + U u / D)
%   final:    a(R) = X^-1 a(Rp) + c;  qdd = (u - U^T a) / D;  a(R) += S qdd
% A free flyer (S = identity, seg_free) has U = D = IA:  dinv(R) holds the Cholesky factor of IA (36),
% u_vec(R) the 6-vector u = tau - pA, and there is no scalar u(R); it passes X* tau to its parent
% (IA - U U^T / D = 0) and its acceleration is a(R) = IA^-1 u, qdd = a(R) - (X^-1 a(Rp) + c).
% A spherical joint (S = [I3; 0], seg_spherical) has U = IA S (u_vec(R), 18: IA's first three columns),
% D = S^T IA S its 3 x 3 block (dinv(R) holds D^-1, 9) and u(R) = tau - S^T pA the 3-vector; the steps
% are the one-DoF joint's with D^-1 a matrix.
% acc(root) is the base acceleration (-gravity). A joint whose sign is -1 (a negative principal axis or
% a joint walked backwards) runs in the coordinate q' = -q along +axis (see the templates).
% With policy articulated_inertia: cached, policy_articulated_inertia.lp splits the first three closures
% (aba_split) into their q-only and their qd/tau parts. With policy frame: root, policy_frame.lp's closures
% replace these (every screw in the root frame).

var(ia(R), articulated_inertia, 36) :- seg_parent(R, _).
var(pa(R), wrench, 6) :- seg_parent(R, _).
var(bias_acc(R), acceleration, 6) :- seg_parent(R, _).
var(u_vec(R), wrench, 6) :- seg_parent(R, _), not seg_spherical(R).
var(u_vec(R), wrench_columns, 18) :- seg_spherical(R).
var(dinv(R), scalar, 1) :- seg_parent(R, _), not seg_free(R), not seg_spherical(R).
var(dinv(R), cholesky_factor, 36) :- seg_free(R).
var(dinv(R), joint_inertia_inverse, 9) :- seg_spherical(R).
var(u(R), scalar, 1) :- seg_parent(R, _), not seg_free(R), not seg_spherical(R).
var(u(R), joint_force_residual, 3) :- seg_spherical(R).   % u = tau - S^T pA

closure(aba_init(R), aba_init) :- seg_parent(R, _), active(articulated), not aba_split, not frame_root.
arg(aba_init(R), inertia, inertia(R)) :- closure(aba_init(R), _).
arg(aba_init(R), twist, twist(R)) :- closure(aba_init(R), _).
arg(aba_init(R), qd, qd(J)) :- closure(aba_init(R), _), seg_joint(R, J, _, _).
arg(aba_init(R), ia, ia(R)) :- closure(aba_init(R), _).
arg(aba_init(R), pa, pa(R)) :- closure(aba_init(R), _).
arg(aba_init(R), bias, bias_acc(R)) :- closure(aba_init(R), _).
variant(aba_init(R), V, X) :- closure(aba_init(R), _), seg_variant(R, V, X).

closure(aba_project(R), aba_project) :- seg_parent(R, _), active(articulated), not aba_split, not frame_root.
arg(aba_project(R), ia, ia(R)) :- closure(aba_project(R), _).
arg(aba_project(R), pa, pa(R)) :- closure(aba_project(R), _).
arg(aba_project(R), tau, tau(J)) :- closure(aba_project(R), _), seg_joint(R, J, _, _).
arg(aba_project(R), u_vec, u_vec(R)) :- closure(aba_project(R), _).
arg(aba_project(R), dinv, dinv(R)) :- closure(aba_project(R), _).
arg(aba_project(R), u, u(R)) :- closure(aba_project(R), _), not seg_free(R).
variant(aba_project(R), V, X) :- closure(aba_project(R), _), seg_variant(R, V, X).

% Only segments whose parent moves pass their articulated inertia on.
closure(aba_to_parent(R), aba_to_parent) :- seg_parent(R, Rp), seg_parent(Rp, _), active(articulated),
                                            not aba_split, not frame_root.
arg(aba_to_parent(R), rel, V) :- closure(aba_to_parent(R), _), rel_of(R, V).
arg(aba_to_parent(R), ia, ia(R)) :- closure(aba_to_parent(R), _).
arg(aba_to_parent(R), pa, pa(R)) :- closure(aba_to_parent(R), _).
arg(aba_to_parent(R), bias, bias_acc(R)) :- closure(aba_to_parent(R), _).
arg(aba_to_parent(R), u_vec, u_vec(R)) :- closure(aba_to_parent(R), _).
arg(aba_to_parent(R), dinv, dinv(R)) :- closure(aba_to_parent(R), _).
arg(aba_to_parent(R), u, u(R)) :- closure(aba_to_parent(R), _), not seg_free(R).
arg(aba_to_parent(R), parent_ia, ia(Rp)) :- closure(aba_to_parent(R), _), seg_parent(R, Rp).
arg(aba_to_parent(R), parent_pa, pa(Rp)) :- closure(aba_to_parent(R), _), seg_parent(R, Rp).
variant(aba_to_parent(R), kind, spherical) :- closure(aba_to_parent(R), _), seg_spherical(R).   % D^-1 a matrix
% a free flyer below a moving joint passes no inertia (Ia = IA - IA IA^-1 IA = 0), only X* (pA + u)
variant(aba_to_parent(R), kind, free) :- closure(aba_to_parent(R), _), seg_free(R).

closure(aba_accel(R), aba_accel) :- seg_parent(R, _), active(articulated), not frame_root.
arg(aba_accel(R), rel, V) :- closure(aba_accel(R), _), rel_of(R, V).
arg(aba_accel(R), parent, acc(Rp)) :- closure(aba_accel(R), _), seg_parent(R, Rp).
arg(aba_accel(R), bias, bias_acc(R)) :- closure(aba_accel(R), _).
arg(aba_accel(R), u_vec, u_vec(R)) :- closure(aba_accel(R), _), not free_split(R).
free_split(R) :- seg_free(R), aba_split.   % a split free flyer's acceleration reads u(R) (policy_articulated_inertia.lp)
arg(aba_accel(R), dinv, dinv(R)) :- closure(aba_accel(R), _).
arg(aba_accel(R), u, u(R)) :- closure(aba_accel(R), _), not active(drivers), not seg_free(R).
arg(aba_accel(R), u, ut(R)) :- closure(aba_accel(R), _), active(drivers), not constraints(_).  % drivers.lp
arg(aba_accel(R), u, uc(R)) :- closure(aba_accel(R), _), constraints(_).
arg(aba_accel(R), out, acc(R)) :- closure(aba_accel(R), _).
arg(aba_accel(R), qdd, qdd(J)) :- closure(aba_accel(R), _), seg_joint(R, J, _, _).
variant(aba_accel(R), V, X) :- closure(aba_accel(R), _), seg_variant(R, V, X).

site(aba_init(R), R, outward, 5) :- closure(aba_init(R), _).
site(aba_project(R), R, inward, 1) :- closure(aba_project(R), _).
site(aba_to_parent(R), R, inward, 2) :- closure(aba_to_parent(R), _).
site(aba_accel(R), R, final, 5) :- closure(aba_accel(R), _).
