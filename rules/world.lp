% world.lp -- the moving segments' motion and inertias in the root frame (Pinocchio's WORLD: root axes,
% the root's origin), summed over subtrees: the ground the centroidal and Coriolis queries stand on
% (centroidal.lp, coriolis.lp). Screws [angular; linear] (dyn2b); a joint of n DoF has n columns.
%
%   outward:  col(R)  = Ad(pose(R)) S                          the joint's columns (columns.lp)
%             ov(R)   = ov(Rp) + col(R) qd                     ov(root) = 0
%             dcol(R) = ov(R) xm col(R)                         the columns' rate of change
%             yc(R)   = oI(R) = X*(pose(R)) I(R) X(pose(R))^-1  the body's inertia starts its composite
%             vc(R)   = [P; h](oI(R), ov(R))                    the body's velocity variation and momentum
%                                                              (dyn2b/momentum.h: dYc/dt, Pinocchio's B)
%   inward:   yc(Rp) += yc(R);  vc(Rp) += vc(R)                 subtree sums; yc(root) (from zero) is the
%                                                              whole body's, vc is not needed above the top
%             G(R)    = yc(R) col(R)                            the subtree's momentum per unit qd (without
%                                                              world_variation: centroidal.lp's own form)
%             D(R)    = yc(R) dcol(R) + A(vc(R)) col(R)         its rate of change, d/dt G(R)
% Rp is R's parent segment; the root is fixed. Every closure is derived when active(world); the outputs'
% demand (demand.lp) keeps those it needs: Ag needs neither ov nor vc, nor a velocity input.

active(position) :- active(world).
active(columns) :- active(world).
% world_variation: some output needs the velocity variations vc (dAg, dhg, C); otherwise the body's
% inertia is written into its composite yc(R) directly, with no copy.
world_variation :- output("dAg").
world_variation :- output("dhg").
world_variation :- active(coriolis).

var(ov(R), twist_root, 6) :- segment_ref(R), active(world).
constant(ov(R), zero) :- root(R), segment_ref(R), active(world).
var(dcol(R), twist_root, 6 * N) :- seg_nv(R, N), active(world).
var(yc(R), rigid_body_inertia_root, 13) :- segment_ref(R), active(world).
var(vc(R), velocity_variation, 15) :- seg_parent(R, _), active(world).
var(gcol(R), momentum_columns, 6 * N) :- seg_nv(R, N), active(world).
var(dgcol(R), momentum_columns, 6 * N) :- seg_nv(R, N), active(world).

% -- outward ------------------------------------------------------------------------------------------
closure(world_twist(R), world_twist) :- seg_parent(R, _), active(world).
arg(world_twist(R), parent, ov(Rp)) :- closure(world_twist(R), _), seg_parent(R, Rp).
arg(world_twist(R), col, col(R)) :- closure(world_twist(R), _).
arg(world_twist(R), qd, qd(J)) :- closure(world_twist(R), _), seg_joint(R, J, _, _).
arg(world_twist(R), out, ov(R)) :- closure(world_twist(R), _).
variant(world_twist(R), n, N) :- closure(world_twist(R), _), seg_nv(R, N).

closure(world_dcol(R), world_dcols) :- seg_parent(R, _), active(world).
arg(world_dcol(R), twist, ov(R)) :- closure(world_dcol(R), _).
arg(world_dcol(R), col, col(R)) :- closure(world_dcol(R), _).
arg(world_dcol(R), out, dcol(R)) :- closure(world_dcol(R), _).
variant(world_dcol(R), n, N) :- closure(world_dcol(R), _), seg_nv(R, N).

% the body's inertia in root axes starts its composite; with the variation, one step writes both
closure(world_inertia(R), inertia_to_world) :- seg_parent(R, _), active(world), not world_variation.
closure(world_inertia(R), body_in_world) :- seg_parent(R, _), active(world), world_variation.
arg(world_inertia(R), pose, pose(R)) :- closure(world_inertia(R), _).
arg(world_inertia(R), inertia, inertia(R)) :- closure(world_inertia(R), _).
arg(world_inertia(R), twist, ov(R)) :- closure(world_inertia(R), body_in_world).
arg(world_inertia(R), out, yc(R)) :- closure(world_inertia(R), _).
arg(world_inertia(R), out_variation, vc(R)) :- closure(world_inertia(R), body_in_world).

closure(yc_zero, zero_array) :- active(world).
arg(yc_zero, out, yc(R)) :- closure(yc_zero, _), root(R), segment_ref(R).
variant(yc_zero, n, 13) :- closure(yc_zero, _).

% -- inward -------------------------------------------------------------------------------------------
closure(yc_up(R), inertia_add) :- seg_parent(R, _), active(world).
arg(yc_up(R), child, yc(R)) :- closure(yc_up(R), _).
arg(yc_up(R), parent, yc(Rp)) :- closure(yc_up(R), _), seg_parent(R, Rp).

closure(vc_up(R), variation_add) :- seg_parent(R, Rp), seg_parent(Rp, _), active(world).
arg(vc_up(R), child, vc(R)) :- closure(vc_up(R), _).
arg(vc_up(R), parent, vc(Rp)) :- closure(vc_up(R), _), seg_parent(R, Rp).

closure(momentum_cols(R), inertia_cols) :- seg_parent(R, _), active(world), world_variation.
arg(momentum_cols(R), inertia, yc(R)) :- closure(momentum_cols(R), _).
arg(momentum_cols(R), col, col(R)) :- closure(momentum_cols(R), _).
arg(momentum_cols(R), out, gcol(R)) :- closure(momentum_cols(R), _).
variant(momentum_cols(R), n, N) :- closure(momentum_cols(R), _), seg_nv(R, N).

closure(momentum_dcols(R), variation_cols) :- seg_parent(R, _), active(world).
arg(momentum_dcols(R), inertia, yc(R)) :- closure(momentum_dcols(R), _).
arg(momentum_dcols(R), variation, vc(R)) :- closure(momentum_dcols(R), _).
arg(momentum_dcols(R), col, col(R)) :- closure(momentum_dcols(R), _).
arg(momentum_dcols(R), dcol, dcol(R)) :- closure(momentum_dcols(R), _).
arg(momentum_dcols(R), out, dgcol(R)) :- closure(momentum_dcols(R), _).
variant(momentum_dcols(R), n, N) :- closure(momentum_dcols(R), _), seg_nv(R, N).

% after the pose (position.lp: 1-3) and the column (columns.lp: 7); the inward ranks leave room below 5
site(world_twist(R), R, outward, 8) :- closure(world_twist(R), _).
site(world_dcol(R), R, outward, 9) :- closure(world_dcol(R), _).
site(world_inertia(R), R, outward, 11) :- closure(world_inertia(R), _).
site(yc_zero, R, outward, 0) :- closure(yc_zero, _), root(R), segment_ref(R).
site(momentum_cols(R), R, inward, 1) :- closure(momentum_cols(R), _).
site(momentum_dcols(R), R, inward, 1) :- closure(momentum_dcols(R), _).
site(yc_up(R), R, inward, 6) :- closure(yc_up(R), _).
site(vc_up(R), R, inward, 6) :- closure(vc_up(R), _).

role(inertia_to_world, pose, in).    role(inertia_to_world, inertia, in). role(inertia_to_world, out, out).
role(world_twist, parent, in).       role(world_twist, col, in).      role(world_twist, qd, in).
role(world_twist, out, out).
role(world_dcols, twist, in).        role(world_dcols, col, in).      role(world_dcols, out, out).
role(body_in_world, pose, in).       role(body_in_world, inertia, in). role(body_in_world, twist, in).
role(body_in_world, out, out).       role(body_in_world, out_variation, out).
role(inertia_add, child, in).        role(inertia_add, parent, acc).
role(variation_add, child, in).      role(variation_add, parent, acc).
role(inertia_cols, inertia, in).     role(inertia_cols, col, in).     role(inertia_cols, out, out).
role(variation_cols, inertia, in).   role(variation_cols, variation, in). role(variation_cols, col, in).
role(variation_cols, dcol, in).      role(variation_cols, out, out).
