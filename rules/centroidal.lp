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

closure(centroid, inertia_com) :- active(centroidal).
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
site(centroidal_momentum, R, final, 1) :- closure(centroidal_momentum, _), root(R), segment_ref(R).
site(centroidal_rate, R, final, 1) :- closure(centroidal_rate, _), root(R), segment_ref(R).
site(centroidal_cols(R), R, final, 2) :- closure(centroidal_cols(R), _).
site(centroidal_dcols(R), R, final, 2) :- closure(centroidal_dcols(R), _).

error(no_joints, none, none) :- active(centroidal), nv(0).

role(momentum_acc, cols, in).        role(momentum_acc, qd, in).      role(momentum_acc, out, acc).
role(momentum_rate_acc, cols, in).   role(momentum_rate_acc, dcols, in). role(momentum_rate_acc, qd, in).
role(momentum_rate_acc, qdd, in).    role(momentum_rate_acc, out, acc).
role(inertia_com, inertia, in).      role(inertia_com, com, out).     role(inertia_com, mass, out).
role(centroidal_momentum, momentum, in). role(centroidal_momentum, com, in). role(centroidal_momentum, out, out).
role(centroidal_cols, cols, in).     role(centroidal_cols, com, in).  role(centroidal_cols, out, out).
role(centroidal_dcols, dcols, in).   role(centroidal_dcols, cols, in). role(centroidal_dcols, com, in).
role(centroidal_dcols, momentum, in). role(centroidal_dcols, mass, in). role(centroidal_dcols, out, out).
