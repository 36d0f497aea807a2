% derivatives_world.lp -- the RNEA partial derivatives in root coordinates (Carpentier & Mansard,
% RSS 2018), for every tree (derivatives.lp: the matrices, support and sweeps they share).
%
% Root axes, reference point the root's origin; per moving segment R (Rp its parent; at the root
% ov = 0 and oa = the base acceleration, -gravity), with the solver's v and a (RNEA's or ABA's):
%   J = Ad(pose) S,  ov = Ad(pose) v,  oa = Ad(pose) a,  oI = pose . I
%   oF = oI oa + ov x* (oI ov), summed over the subtree: the composite wrench in root axes
%   B: the velocity variation of the body wrench, B x = x x* (oI ov) + ov x* (oI x) - oI (ov x x);
%      written out, B x = [B11 x_ang; 2 x_ang x f], f the linear part of oI ov (9 + 3 numbers)
% q_K moves K's subtree rigidly along J_K (every root-frame quantity of it turns by J_K x) and adds
% to every body in it the same twist and acceleration (dv, da); qd_K adds J_K and da_v:
%   column seeds at K:  dv = ov(Kp) x J;  da = oa(Kp) x J + ov(Kp) x dv;  da_v = ov(K) x J + dv
%   composites:         Yc(R) = oI(R) + sum of the children's Yc;  Bc(R), oF(R) likewise
%   at K:               dFq = Yc da + Bc dv + J x* oF;  dFv = Yc da_v + Bc J     (of K's subtree)
%   at R:               fa = Yc J,  bj = Bc^T J  (= [B11^T J_ang + 2 f x J_lin; 0], 3 numbers)
%   entries:            R at or above K:    dtau_R/dq_K = J_R . dFq(K),  dtau_R/dqd_K = J_R . dFv(K)
%                       R strictly below K: dtau_R/dq_K = fa(R) . da(K) + bj(R) . dv(K)_ang,
%                                           dtau_R/dqd_K = fa(R) . da_v(K) + bj(R) . J_K,ang
% (tau_R = J_R . F_R does not change under the rigid motion, which leaves dot products alone.)
% O(1) 6-vector work per segment and two dot products per entry, instead of derivatives.lp's
% transforms and body terms per entry.
% A joint of several DoF (a spherical joint, a free flyer; q in Pinocchio's tangent convention, the
% joint's motion times exp(dx)) is one column J_c per DoF c, each seeded as above with ov(K), and its
% entries are blocks (variant block: rows and columns n_R x n_K). The diagonal block of such a joint
% turns its own columns too (J_c xm J_i, zero for one DoF): dtau_i/dq_c = J_i . dFq(K)_c + (J_c xm J_i) . oF.

% world_derivatives: the derivatives are asked for; they read the columns J = col(R).
world_derivatives :- active(derivatives).
active(columns) :- world_derivatives.

% wmotion(R, V, A): the root-frame twist and acceleration of segment R (the root's own at the root).
wmotion(R, twist(R), acc(R)) :- root(R), segment_ref(R), world_derivatives.
wmotion(R, wv(R), wa(R)) :- seg_parent(R, _), world_derivatives.

% Per moving segment R, in root axes: wv, wa = ov, oa; wf = oF (composite once summed); yc, bc = Yc, Bc
% (composite once summed); wdv, wda, wdav = the column seeds dv, da, da_v; dfq, dfv = dFq, dFv; fa, bj.
var(wv(R), twist, 6) :- seg_parent(R, _), world_derivatives.
var(wa(R), acceleration, 6) :- seg_parent(R, _), world_derivatives.
var(wf(R), wrench, 6) :- seg_parent(R, _), world_derivatives.
var(yc(R), rigid_body_inertia, 13) :- seg_parent(R, _), world_derivatives.
var(bc(R), velocity_variation, 12) :- seg_parent(R, _), world_derivatives.
var(wdv(R), twist_derivative, 6 * D) :- seg_nv(R, D), world_derivatives.
var(wda(R), acceleration_derivative, 6 * D) :- seg_nv(R, D), world_derivatives.
var(wdav(R), acceleration_derivative, 6 * D) :- seg_nv(R, D), world_derivatives.
var(dfq(R), wrench_derivative, 6 * D) :- seg_nv(R, D), world_derivatives.
var(dfv(R), wrench_derivative, 6 * D) :- seg_nv(R, D), world_derivatives.
var(fa(R), wrench, 6 * D) :- seg_nv(R, D), world_derivatives.
var(bj(R), wrench_derivative, 3 * D) :- seg_nv(R, D), world_derivatives.

% -- outward: root-frame motion and body terms, then the column seeds ------------------------------
closure(wbody(R), world_body) :- seg_parent(R, _), world_derivatives.
arg(wbody(R), pose, pose(R)) :- closure(wbody(R), _).
arg(wbody(R), inertia, inertia(R)) :- closure(wbody(R), _).
arg(wbody(R), twist, twist(R)) :- closure(wbody(R), _).
arg(wbody(R), acc, acc(R)) :- closure(wbody(R), _).
arg(wbody(R), ov, wv(R)) :- closure(wbody(R), _).
arg(wbody(R), oa, wa(R)) :- closure(wbody(R), _).
arg(wbody(R), yc, yc(R)) :- closure(wbody(R), _).
arg(wbody(R), bc, bc(R)) :- closure(wbody(R), _).
arg(wbody(R), wrench, wf(R)) :- closure(wbody(R), _).

closure(wseed(R), world_seed) :- seg_parent(R, _), world_derivatives.
arg(wseed(R), col, col(R)) :- closure(wseed(R), _).
arg(wseed(R), parent_ov, V) :- closure(wseed(R), _), seg_parent(R, Rp), not root(Rp), wmotion(Rp, V, _).
arg(wseed(R), parent_oa, A) :- closure(wseed(R), _), seg_parent(R, Rp), wmotion(Rp, _, A).
arg(wseed(R), ov, wv(R)) :- closure(wseed(R), _).
arg(wseed(R), dv, wdv(R)) :- closure(wseed(R), _).
arg(wseed(R), da, wda(R)) :- closure(wseed(R), _).
arg(wseed(R), dav, wdav(R)) :- closure(wseed(R), _).
variant(wseed(R), deriv, rest) :- closure(wseed(R), _), seg_parent(R, Rp), root(Rp).
variant(wseed(R), n, D) :- closure(wseed(R), _), seg_nv(R, D), D > 1.
% The seeds of a free flyer's six columns are derived at a floating base only (its parent the root).
error(free_flyer_not_base, J, Q) :- needed_closure(wseed(R)), seg_joint(R, J, _, _), joint_kind(J, free),
        not variant(wseed(R), deriv, rest), solver(_, Q).

% -- inward: the composite wrench in root axes, the column wrenches, the entries, the composites ------
closure(wforce(R), world_force) :- seg_parent(R, _), world_derivatives.
arg(wforce(R), col, col(R)) :- closure(wforce(R), _).
arg(wforce(R), yc, yc(R)) :- closure(wforce(R), _).
arg(wforce(R), bc, bc(R)) :- closure(wforce(R), _).
arg(wforce(R), wrench, wf(R)) :- closure(wforce(R), _).
arg(wforce(R), dv, wdv(R)) :- closure(wforce(R), _).
arg(wforce(R), da, wda(R)) :- closure(wforce(R), _).
arg(wforce(R), dav, wdav(R)) :- closure(wforce(R), _).
arg(wforce(R), dfq, dfq(R)) :- closure(wforce(R), _).
arg(wforce(R), dfv, dfv(R)) :- closure(wforce(R), _).
arg(wforce(R), fa, fa(R)) :- closure(wforce(R), _).
arg(wforce(R), bj, bj(R)) :- closure(wforce(R), _).
variant(wforce(R), n, D) :- closure(wforce(R), _), seg_nv(R, D), D > 1.

% wentry(R, K): row R, column K of dtau/dq and dtau/dqd (R at or above K, or strictly below it).
closure(wentry(R, K), world_entry_up) :- below(K, R), world_derivatives.
closure(wentry(R, K), world_entry_down) :- strictly_below(R, K), world_derivatives.
arg(wentry(R, K), col, col(R)) :- closure(wentry(R, K), world_entry_up).
arg(wentry(R, K), dfq, dfq(K)) :- closure(wentry(R, K), world_entry_up).
arg(wentry(R, K), dfv, dfv(K)) :- closure(wentry(R, K), world_entry_up).
arg(wentry(R, K), fa, fa(R)) :- closure(wentry(R, K), world_entry_down).
arg(wentry(R, K), bj, bj(R)) :- closure(wentry(R, K), world_entry_down).
arg(wentry(R, K), col, col(K)) :- closure(wentry(R, K), world_entry_down).
arg(wentry(R, K), dv, wdv(K)) :- closure(wentry(R, K), world_entry_down).
arg(wentry(R, K), da, wda(K)) :- closure(wentry(R, K), world_entry_down).
arg(wentry(R, K), dav, wdav(K)) :- closure(wentry(R, K), world_entry_down).
arg(wentry(R, K), out, elem(dtau_dq, at(JR, JK))) :- closure(wentry(R, K), _),
                                                    seg_joint(R, JR, _, _), seg_joint(K, JK, _, _).
arg(wentry(R, K), out_v, elem(dtau_dqd, at(JR, JK))) :- closure(wentry(R, K), _),
                                                       seg_joint(R, JR, _, _), seg_joint(K, JK, _, _).
% blocks of joints of several DoF: nv(R) x nv(K) entries, rows nv apart; the diagonal block reads oF(K)
multi_entry(R, K) :- closure(wentry(R, K), _), seg_nv(R, D), D > 1.
multi_entry(R, K) :- closure(wentry(R, K), _), seg_nv(K, D), D > 1.
variant(wentry(R, K), rows, D) :- multi_entry(R, K), seg_nv(R, D).
variant(wentry(R, K), cols, D) :- multi_entry(R, K), seg_nv(K, D).
variant(wentry(R, K), stride, N) :- multi_entry(R, K), nv(N).
variant(wentry(R, R), deriv, self) :- multi_entry(R, R).
arg(wentry(R, R), wrench, wf(R)) :- multi_entry(R, R).

closure(wup(R), world_composite_up) :- seg_parent(R, Rp), seg_parent(Rp, _), world_derivatives.
arg(wup(R), yc, yc(R)) :- closure(wup(R), _).
arg(wup(R), bc, bc(R)) :- closure(wup(R), _).
arg(wup(R), parent_yc, yc(Rp)) :- closure(wup(R), _), seg_parent(R, Rp).
arg(wup(R), parent_bc, bc(Rp)) :- closure(wup(R), _), seg_parent(R, Rp).
arg(wup(R), wrench, wf(R)) :- closure(wup(R), _).
arg(wup(R), parent_wrench, wf(Rp)) :- closure(wup(R), _), seg_parent(R, Rp).

site(wbody(R), R, d_outward, 1) :- closure(wbody(R), _).
site(wseed(R), R, d_outward, 2) :- closure(wseed(R), _).
site(wforce(R), R, d_inward, 1) :- closure(wforce(R), _).
site(wentry(R, K), K, d_inward, 2) :- closure(wentry(R, K), _).
site(wup(R), R, d_inward, 3) :- closure(wup(R), _).
