% centroidal.lp -- the centroidal momentum matrix Ag(q), the centroidal momentum hg = Ag qd and their time
% variations dAg(q, qd) and dhg = Ag qdd + dAg qd (Pinocchio's ccrba / computeCentroidalMap,
% computeCentroidalMomentum, dccrba, computeCentroidalMomentumTimeVariation): momenta [linear; angular]
% about the centre of mass in root axes (world-aligned), from world.lp's subtree momenta G and D:
%
%   inward:  h0  += G(R) qd(R);  dh0 += G(R) qdd(R) + D(R) qd(R)      about the root's origin, from zero
%            com, m = yc(root)                                         the whole body's centre of mass, mass
%   final:   hg  = [h0_f; h0_n + h0_f x com];  dhg = [dh0_f; dh0_n + dh0_f x com]
%            Ag[:, R]  = [G_f; G_n + G_f x com](R)                     G's moment about the centre of mass
%            dAg[:, R] = [D_f; D_n + D_f x com + G_f x vcom](R)        vcom = h0_f / m
% (n, f: a momentum's angular and linear parts.) Ag and dAg are 6 x nv, row-major, rows [linear; angular];
% a joint of n DoF has n columns from its idx_v on (a free flyer six, in the order of its qd).
%
% Without dAg and dhg (world_variation, world.lp), G and the centre of mass come from the subtree inertias
% in the segments' own frames, each moved to its parent through the joint (X = C . J(q): with C's
% literals, codegen/lower.py inertia_move_literal) instead of every body's inertia turned to root axes:
%   inward:  lic(R) = I(R) + sum over the children C of X_C* lic(C) X_C^-1
%            G(R) = X*(pose(R)) lic(R) S_R
%            s = sum over the top segments T of [R_T h_T + m_T p_T; m_T](lic(T));  com, m = s.h / s.m, s.m

var("Ag", centroidal_map, 6 * N) :- active(centroidal), nv(N).
var("dAg", centroidal_map_variation, 6 * N) :- active(centroidal), nv(N).
var("hg", centroidal_momentum, 6) :- active(centroidal).
var("dhg", centroidal_momentum_variation, 6) :- active(centroidal).
var(centroid, position, 3) :- active(centroidal).
var(total_mass, mass, 1) :- active(centroidal).
var(h0, momentum_root, 6) :- active(centroidal).
var(dh0, momentum_root, 6) :- active(centroidal).
shape("Ag", matrix(6, N)) :- output("Ag"), nv(N).
shape("dAg", matrix(6, N)) :- output("dAg"), nv(N).

closure(h0_zero, zero_array) :- active(centroidal).
arg(h0_zero, out, h0) :- closure(h0_zero, _).
variant(h0_zero, n, 6) :- closure(h0_zero, _).
closure(dh0_zero, zero_array) :- active(centroidal).
arg(dh0_zero, out, dh0) :- closure(dh0_zero, _).
variant(dh0_zero, n, 6) :- closure(dh0_zero, _).

closure(momentum_add(R), momentum_acc) :- seg_parent(R, _), active(centroidal).
arg(momentum_add(R), cols, gcol(R)) :- closure(momentum_add(R), _).
arg(momentum_add(R), qd, qd(J)) :- closure(momentum_add(R), _), seg_joint(R, J, _, _).
arg(momentum_add(R), out, h0) :- closure(momentum_add(R), _).
variant(momentum_add(R), n, N) :- closure(momentum_add(R), _), seg_nv(R, N).

closure(momentum_rate_add(R), momentum_rate_acc) :- seg_parent(R, _), active(centroidal).
arg(momentum_rate_add(R), cols, gcol(R)) :- closure(momentum_rate_add(R), _).
arg(momentum_rate_add(R), dcols, dgcol(R)) :- closure(momentum_rate_add(R), _).
arg(momentum_rate_add(R), qd, qd(J)) :- closure(momentum_rate_add(R), _), seg_joint(R, J, _, _).
arg(momentum_rate_add(R), qdd, qdd(J)) :- closure(momentum_rate_add(R), _), seg_joint(R, J, _, _).
arg(momentum_rate_add(R), out, dh0) :- closure(momentum_rate_add(R), _).
variant(momentum_rate_add(R), n, N) :- closure(momentum_rate_add(R), _), seg_nv(R, N).

centroidal_local :- active(centroidal), not world_variation.
var(lic(R), rigid_body_inertia, 13) :- seg_parent(R, _), centroidal_local.
var(top_moment(R), first_moment_and_mass, 4) :- seg_parent(R, Rp), root(Rp), centroidal_local.
var(top_moments, first_moment_and_mass, 4) :- centroidal_local.

closure(lic_init(R), inertia_copy) :- seg_parent(R, _), centroidal_local.
arg(lic_init(R), in, inertia(R)) :- closure(lic_init(R), _).
arg(lic_init(R), out, lic(R)) :- closure(lic_init(R), _).

closure(lic_up(R), inertia_through_joint) :- seg_parent(R, Rp), seg_parent(Rp, _), centroidal_local.
arg(lic_up(R), child, lic(R)) :- closure(lic_up(R), _).
arg(lic_up(R), parent, lic(Rp)) :- closure(lic_up(R), _), seg_parent(R, Rp).
arg(lic_up(R), q, q(J)) :- closure(lic_up(R), _), seg_joint(R, J, _, _).
arg(lic_up(R), offset, const_pose(P)) :- closure(lic_up(R), _), seg_joint(R, _, P, _), seg(P, Rp), P != Rp.
variant(lic_up(R), V, X) :- closure(lic_up(R), _), seg_variant(R, V, X).
variant(lic_up(R), offset, identity) :- closure(lic_up(R), _), seg_joint(R, _, P, _), seg(P, P).
variant(lic_up(R), coords, cos_sin) :- closure(lic_up(R), _), seg_joint(R, J, _, _), continuous_joint(J).

closure(momentum_local(R), momentum_cols_local) :- seg_parent(R, _), centroidal_local.
arg(momentum_local(R), pose, pose(R)) :- closure(momentum_local(R), _).
arg(momentum_local(R), inertia, lic(R)) :- closure(momentum_local(R), _).
arg(momentum_local(R), out, gcol(R)) :- closure(momentum_local(R), _).
variant(momentum_local(R), V, X) :- closure(momentum_local(R), _), seg_variant(R, V, X).
variant(momentum_local(R), n, N) :- closure(momentum_local(R), _), seg_nv(R, N).

closure(top_moment(R), com_segment) :- seg_parent(R, Rp), root(Rp), centroidal_local.
arg(top_moment(R), pose, pose(R)) :- closure(top_moment(R), _).
arg(top_moment(R), inertia, lic(R)) :- closure(top_moment(R), _).
arg(top_moment(R), out, top_moment(R)) :- closure(top_moment(R), _).
closure(top_moments_zero, zero_array) :- centroidal_local.
arg(top_moments_zero, out, top_moments) :- closure(top_moments_zero, _).
variant(top_moments_zero, n, 4) :- closure(top_moments_zero, _).
closure(top_moment_add(R), com_to_parent) :- seg_parent(R, Rp), root(Rp), centroidal_local.
arg(top_moment_add(R), child, top_moment(R)) :- closure(top_moment_add(R), _).
arg(top_moment_add(R), parent, top_moments) :- closure(top_moment_add(R), _).
closure(centroid_local, com_total) :- centroidal_local.
arg(centroid_local, sum, top_moments) :- closure(centroid_local, _).
arg(centroid_local, com, centroid) :- closure(centroid_local, _).
arg(centroid_local, mass, total_mass) :- closure(centroid_local, _).

closure(centroid, inertia_com) :- active(centroidal), world_variation.
arg(centroid, inertia, yc(R)) :- closure(centroid, _), root(R), segment_ref(R).
arg(centroid, com, centroid) :- closure(centroid, _).
arg(centroid, mass, total_mass) :- closure(centroid, _).

closure(centroidal_momentum, centroidal_momentum) :- active(centroidal).
arg(centroidal_momentum, momentum, h0) :- closure(centroidal_momentum, _).
arg(centroidal_momentum, com, centroid) :- closure(centroidal_momentum, _).
arg(centroidal_momentum, out, "hg") :- closure(centroidal_momentum, _).

closure(centroidal_rate, centroidal_momentum) :- active(centroidal).
arg(centroidal_rate, momentum, dh0) :- closure(centroidal_rate, _).
arg(centroidal_rate, com, centroid) :- closure(centroidal_rate, _).
arg(centroidal_rate, out, "dhg") :- closure(centroidal_rate, _).

closure(centroidal_cols(R), centroidal_cols) :- seg_parent(R, _), active(centroidal).
arg(centroidal_cols(R), cols, gcol(R)) :- closure(centroidal_cols(R), _).
arg(centroidal_cols(R), com, centroid) :- closure(centroidal_cols(R), _).
arg(centroidal_cols(R), out, elem("Ag", col(J))) :- closure(centroidal_cols(R), _), seg_joint(R, J, _, _).
variant(centroidal_cols(R), n, N) :- closure(centroidal_cols(R), _), seg_nv(R, N).
variant(centroidal_cols(R), stride, N) :- closure(centroidal_cols(R), _), nv(N).

closure(centroidal_dcols(R), centroidal_dcols) :- seg_parent(R, _), active(centroidal).
arg(centroidal_dcols(R), dcols, dgcol(R)) :- closure(centroidal_dcols(R), _).
arg(centroidal_dcols(R), cols, gcol(R)) :- closure(centroidal_dcols(R), _).
arg(centroidal_dcols(R), com, centroid) :- closure(centroidal_dcols(R), _).
arg(centroidal_dcols(R), momentum, h0) :- closure(centroidal_dcols(R), _).
arg(centroidal_dcols(R), mass, total_mass) :- closure(centroidal_dcols(R), _).
arg(centroidal_dcols(R), out, elem("dAg", col(J))) :- closure(centroidal_dcols(R), _), seg_joint(R, J, _, _).
variant(centroidal_dcols(R), n, N) :- closure(centroidal_dcols(R), _), seg_nv(R, N).
variant(centroidal_dcols(R), stride, N) :- closure(centroidal_dcols(R), _), nv(N).

site(h0_zero, R, outward, 0) :- closure(h0_zero, _), root(R), segment_ref(R).
site(dh0_zero, R, outward, 0) :- closure(dh0_zero, _), root(R), segment_ref(R).
site(momentum_add(R), R, inward, 2) :- closure(momentum_add(R), _).
site(momentum_rate_add(R), R, inward, 2) :- closure(momentum_rate_add(R), _).
site(centroid, R, inward, 9) :- closure(centroid, _), root(R), segment_ref(R).
site(lic_init(R), R, outward, 13) :- closure(lic_init(R), _).
site(lic_up(R), R, inward, 6) :- closure(lic_up(R), _).
site(momentum_local(R), R, inward, 1) :- closure(momentum_local(R), _).
site(top_moment(R), R, inward, 7) :- closure(top_moment(R), _).
site(top_moment_add(R), R, inward, 8) :- closure(top_moment_add(R), _).
site(top_moments_zero, R, outward, 0) :- closure(top_moments_zero, _), root(R), segment_ref(R).
site(centroid_local, R, inward, 9) :- closure(centroid_local, _), root(R), segment_ref(R).
site(centroidal_momentum, R, final, 1) :- closure(centroidal_momentum, _), root(R), segment_ref(R).
site(centroidal_rate, R, final, 1) :- closure(centroidal_rate, _), root(R), segment_ref(R).
site(centroidal_cols(R), R, final, 2) :- closure(centroidal_cols(R), _).
site(centroidal_dcols(R), R, final, 2) :- closure(centroidal_dcols(R), _).

error(no_joints, none, none) :- active(centroidal), nv(0).

role(momentum_acc, cols, in).        role(momentum_acc, qd, in).      role(momentum_acc, out, acc).
role(momentum_rate_acc, cols, in).   role(momentum_rate_acc, dcols, in). role(momentum_rate_acc, qd, in).
role(momentum_rate_acc, qdd, in).    role(momentum_rate_acc, out, acc).
role(inertia_through_joint, child, in). role(inertia_through_joint, parent, acc).
role(inertia_through_joint, q, in).  role(inertia_through_joint, offset, in).
role(momentum_cols_local, pose, in). role(momentum_cols_local, inertia, in). role(momentum_cols_local, out, out).
role(inertia_com, inertia, in).      role(inertia_com, com, out).     role(inertia_com, mass, out).
role(centroidal_momentum, momentum, in). role(centroidal_momentum, com, in). role(centroidal_momentum, out, out).
role(centroidal_cols, cols, in).     role(centroidal_cols, com, in).  role(centroidal_cols, out, out).
role(centroidal_dcols, dcols, in).   role(centroidal_dcols, cols, in). role(centroidal_dcols, com, in).
role(centroidal_dcols, momentum, in). role(centroidal_dcols, mass, in). role(centroidal_dcols, out, out).
