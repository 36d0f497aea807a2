% grasp_blocks.lp -- a grasp's constraints propagated together: the hybrid-dynamics sweeps of drivers.lp
% on blocks of constraint directions instead of one direction at a time.
%
% A grasp G (grasps.lp) constrains k = 6 (weld) or 3 (point contact) unit wrenches at once, rows
% X0 .. X0 + k - 1 of the constraint system (cindex of lc(G, Dir), contiguous). drivers.lp would carry
% each row's two sides separately; here each side is one instance I = gside(G, of | wrt) whose force is
% a 6 x k matrix D (k wrenches side by side), so a step is one closure per grasp side and segment, with
% drivers.lp's equations column by column:
%   sd(I, R)  = S^T D(I, R)                                   (k values; at a free flyer sd = D)
%   D(I, Rp)  = X_R^-* (D(I, R) - U_R D_R^-1 sd(I, R))        (nothing passes a free flyer)
%   e(X0..)  += D^T bias(R) + sd D_R^-1 (ut(R) - U_R . bias(R))   (free flyer: D^T IA^-1 ut)
%   e(X0..)  += D(I, root)^T acc(root)
%   L(X1.., X2..) += sd(I1, R) D_R^-1 sd(I2, R)^T             (free flyer: D1^T IA^-1 D2), both orders
%   uc(R)    += sd(I, R) nu(X0..)                             (free flyer: D nu)
% The of side's D at O's segment is a constant, X*_{Ro<-O} [d_1 .. d_k]; the wrt side's is -X*_{Rw<-O}
% [d_1 .. d_k], from the poses at run time (loops.lp cut_direction, k columns at once); the drift of
% all k rows is one closure (loops.lp cut_drift).
% The blocks apply when the grasps are the only constraints, on one-DoF joints and free flyers, with
% the default policies; otherwise grasps.lp hands the rows to drivers.lp one by one (the same system).

% -- when: grasps only (no joint loop, no acceleration constraint), no spherical joint on their paths --
scalar_constraint :- joint_loop_constraint(_, _, _, _).
scalar_constraint :- hd_driver(_, acceleration_constraint, _).
grasp_side(gside(G, of), G, Ro) :- grasp_row(_, G, _), cut(G, O, _), seg(O, Ro).
grasp_side(gside(G, wrt), G, Rw) :- grasp_row(_, G, _), cut(G, _, W), seg(W, Rw).
side_path(I, R) :- grasp_side(I, _, R).
side_path(I, Rp) :- side_path(I, R), seg_parent(R, Rp), not seg_free(R).
blocks_unsupported :- side_path(_, R), seg_spherical(R).
blocks_unsupported :- aba_split.
blocks_unsupported :- frame_root.
grasp_blocks :- grasp_row(_, _, _), not scalar_constraint, not blocks_unsupported.

constraint(K) :- grasp_row(K, _, _), grasp_blocks.

% block(G, X0, N): grasp G's rows are X0 .. X0 + N - 1; block_at(I, R): instance I's force reaches R.
block(G, X0, N) :- grasp_blocks, grasp_row(_, G, _), X0 = #min{ X : grasp_row(K, G, _), cindex(K, X) },
                   N = #count{ K : grasp_row(K, G, _) }.
block_at(I, R) :- grasp_blocks, side_path(I, R).
block_of(I, X0, N) :- grasp_side(I, G, _), block(G, X0, N).
block_moving(I, R) :- block_at(I, R), seg_parent(R, _).
block_root(I, R) :- block_at(I, R), root(R).

var(bdir(I, R), wrench_list, 6 * N) :- block_at(I, R), block_of(I, _, N).
% bdir_local(G): the unit wrenches d_1 .. d_k of G's rows, in O's axes (loops.lp cdir_local, side by side).
var(bdir_local(G), wrench_list, 6 * N) :- block(G, _, N).
constant(bdir_local(G), grasp_unit_directions(G)) :- block(G, _, _).
var(bsd(I, R), scalar, N) :- block_moving(I, R), not seg_free(R), block_of(I, _, N).
constant(bdir(gside(G, of), Ro), grasp_directions(G, O, Ro)) :- grasp_side(gside(G, of), G, Ro), cut(G, O, _),
                                                               grasp_blocks.

role(grasp_cut_directions, dir, in). role(grasp_cut_directions, pose_seg, in).
role(grasp_cut_directions, pose_of, in). role(grasp_cut_directions, out, out).
role(grasp_drift, dir, in). role(grasp_drift, pose_wrt, in). role(grasp_drift, pose_of, in).
role(grasp_drift, twist_of, in).
role(grasp_drift, twist_wrt, in). role(grasp_drift, rhs, out).
role(block_project, dir, in). role(block_project, out, out).
role(block_to_parent, rel, in). role(block_to_parent, dir, in). role(block_to_parent, sd, in).
role(block_to_parent, u_vec, in). role(block_to_parent, dinv, in). role(block_to_parent, out, out).
role(block_energy, dir, in). role(block_energy, sd, in). role(block_energy, bias, in).
role(block_energy, u_vec, in). role(block_energy, dinv, in). role(block_energy, ut, in).
role(block_energy, evec, acc).
role(block_energy_root, dir, in). role(block_energy_root, acc, in). role(block_energy_root, evec, acc).
role(block_coupling, sd1, in). role(block_coupling, sd2, in). role(block_coupling, dinv, in).
role(block_coupling, lmat, acc).
role(block_u, sd, in). role(block_u, nu, in). role(block_u, out, acc).

% The wrt side's directions and the drift, where the cut is placed and moving (loops.lp loop_site).
closure(grasp_cut_directions(G), grasp_cut_directions) :- grasp_side(gside(G, wrt), G, _), grasp_blocks.
arg(grasp_cut_directions(G), dir, bdir_local(G)) :- closure(grasp_cut_directions(G), _).
arg(grasp_cut_directions(G), pose_seg, pose(Rw)) :- closure(grasp_cut_directions(G), _),
                                                   grasp_side(gside(G, wrt), G, Rw).
arg(grasp_cut_directions(G), pose_of, pose(O)) :- closure(grasp_cut_directions(G), _), cut(G, O, _).
arg(grasp_cut_directions(G), out, bdir(gside(G, wrt), Rw)) :- closure(grasp_cut_directions(G), _),
                                                             grasp_side(gside(G, wrt), G, Rw).
variant(grasp_cut_directions(G), n, N) :- closure(grasp_cut_directions(G), _), block(G, _, N).

closure(grasp_drift(G), grasp_drift) :- grasp_side(gside(G, wrt), G, _), grasp_blocks.
arg(grasp_drift(G), dir, bdir_local(G)) :- closure(grasp_drift(G), _).
arg(grasp_drift(G), pose_wrt, pose(W)) :- closure(grasp_drift(G), _), cut(G, _, W).
arg(grasp_drift(G), pose_of, pose(O)) :- closure(grasp_drift(G), _), cut(G, O, _).
arg(grasp_drift(G), twist_of, V) :- closure(grasp_drift(G), _), cut_twist(G, of, V).
arg(grasp_drift(G), twist_wrt, V) :- closure(grasp_drift(G), _), cut_twist(G, wrt, V).
arg(grasp_drift(G), rhs, rhs) :- closure(grasp_drift(G), _).
variant(grasp_drift(G), n, N) :- closure(grasp_drift(G), _), block(G, _, N).
variant(grasp_drift(G), x, X0) :- closure(grasp_drift(G), _), block(G, X0, _).

site(grasp_cut_directions(G), R, outward, 11) :- closure(grasp_cut_directions(G), _), loop_site(G, R).
site(grasp_drift(G), R, outward, 11) :- closure(grasp_drift(G), _), loop_site(G, R).

% -- inward: project, accumulate energy and coupling, pass on ----------------------------------------
closure(block_project(I, R), block_project) :- block_moving(I, R), not seg_free(R).
arg(block_project(I, R), dir, bdir(I, R)) :- closure(block_project(I, R), _).
arg(block_project(I, R), out, bsd(I, R)) :- closure(block_project(I, R), _).
variant(block_project(I, R), V, X) :- closure(block_project(I, R), _), seg_variant(R, V, X).
variant(block_project(I, R), n, N) :- closure(block_project(I, R), _), block_of(I, _, N).

closure(block_energy(I, R), block_energy) :- block_moving(I, R).
arg(block_energy(I, R), dir, bdir(I, R)) :- closure(block_energy(I, R), _).
arg(block_energy(I, R), sd, bsd(I, R)) :- closure(block_energy(I, R), _), not seg_free(R).
arg(block_energy(I, R), bias, bias_acc(R)) :- closure(block_energy(I, R), _), not seg_free(R).
arg(block_energy(I, R), u_vec, u_vec(R)) :- closure(block_energy(I, R), _), not seg_free(R).
arg(block_energy(I, R), dinv, dinv(R)) :- closure(block_energy(I, R), _).
arg(block_energy(I, R), ut, ut(R)) :- closure(block_energy(I, R), _).
arg(block_energy(I, R), evec, evec) :- closure(block_energy(I, R), _).
variant(block_energy(I, R), kind, free) :- closure(block_energy(I, R), _), seg_free(R).
variant(block_energy(I, R), n, N) :- closure(block_energy(I, R), _), block_of(I, _, N).
variant(block_energy(I, R), x, X) :- closure(block_energy(I, R), _), block_of(I, X, _).

closure(block_energy_root(I), block_energy_root) :- block_root(I, _).
arg(block_energy_root(I), dir, bdir(I, R)) :- closure(block_energy_root(I), _), block_root(I, R).
arg(block_energy_root(I), acc, acc(R)) :- closure(block_energy_root(I), _), block_root(I, R).
arg(block_energy_root(I), evec, evec) :- closure(block_energy_root(I), _).
variant(block_energy_root(I), n, N) :- closure(block_energy_root(I), _), block_of(I, _, N).
variant(block_energy_root(I), x, X) :- closure(block_energy_root(I), _), block_of(I, X, _).

% block_coupling(I1, I2, R): instances I1 <= I2 meet at R; an instance with itself adds once.
closure(block_coupling(I1, I2, R), block_coupling) :- block_moving(I1, R), block_moving(I2, R), I1 <= I2.
arg(block_coupling(I1, I2, R), sd1, V) :- closure(block_coupling(I1, I2, R), _), not seg_free(R), V = bsd(I1, R).
arg(block_coupling(I1, I2, R), sd2, V) :- closure(block_coupling(I1, I2, R), _), not seg_free(R), V = bsd(I2, R).
arg(block_coupling(I1, I2, R), sd1, V) :- closure(block_coupling(I1, I2, R), _), seg_free(R), V = bdir(I1, R).
arg(block_coupling(I1, I2, R), sd2, V) :- closure(block_coupling(I1, I2, R), _), seg_free(R), V = bdir(I2, R).
arg(block_coupling(I1, I2, R), dinv, dinv(R)) :- closure(block_coupling(I1, I2, R), _).
arg(block_coupling(I1, I2, R), lmat, lmat) :- closure(block_coupling(I1, I2, R), _).
variant(block_coupling(I1, I2, R), kind, free) :- closure(block_coupling(I1, I2, R), _), seg_free(R).
variant(block_coupling(I, I, R), once, 1) :- closure(block_coupling(I, I, R), _).
variant(block_coupling(I1, I2, R), n1, N) :- closure(block_coupling(I1, I2, R), _), block_of(I1, _, N).
variant(block_coupling(I1, I2, R), n2, N) :- closure(block_coupling(I1, I2, R), _), block_of(I2, _, N).
variant(block_coupling(I1, I2, R), x1, X) :- closure(block_coupling(I1, I2, R), _), block_of(I1, X, _).
variant(block_coupling(I1, I2, R), x2, X) :- closure(block_coupling(I1, I2, R), _), block_of(I2, X, _).
variant(block_coupling(I1, I2, R), m, M) :- closure(block_coupling(I1, I2, R), _), constraints(M).

closure(block_to_parent(I, R), block_to_parent) :- block_at(I, Rp), block_moving(I, R), seg_parent(R, Rp).
arg(block_to_parent(I, R), rel, V) :- closure(block_to_parent(I, R), _), rel_of(R, V).
arg(block_to_parent(I, R), dir, bdir(I, R)) :- closure(block_to_parent(I, R), _).
arg(block_to_parent(I, R), sd, bsd(I, R)) :- closure(block_to_parent(I, R), _).
arg(block_to_parent(I, R), u_vec, u_vec(R)) :- closure(block_to_parent(I, R), _).
arg(block_to_parent(I, R), dinv, dinv(R)) :- closure(block_to_parent(I, R), _).
arg(block_to_parent(I, R), out, bdir(I, Rp)) :- closure(block_to_parent(I, R), _), seg_parent(R, Rp).
variant(block_to_parent(I, R), n, N) :- closure(block_to_parent(I, R), _), block_of(I, _, N).

site(block_project(I, R), R, inward, 4) :- closure(block_project(I, R), _).
site(block_energy(I, R), R, inward, 6) :- closure(block_energy(I, R), _).
site(block_coupling(I1, I2, R), R, inward, 7) :- closure(block_coupling(I1, I2, R), _).
site(block_to_parent(I, R), R, inward, 8) :- closure(block_to_parent(I, R), _).
site(block_energy_root(I), R, final, 0) :- closure(block_energy_root(I), _), root_site(R).

% -- final: the constraint forces into each segment's joint-space force -----------------------------
closure(block_u(I, R), block_u) :- block_moving(I, R).
arg(block_u(I, R), sd, bsd(I, R)) :- closure(block_u(I, R), _), not seg_free(R).
arg(block_u(I, R), sd, bdir(I, R)) :- closure(block_u(I, R), _), seg_free(R).
arg(block_u(I, R), nu, nu) :- closure(block_u(I, R), _).
arg(block_u(I, R), out, uc(R)) :- closure(block_u(I, R), _).
variant(block_u(I, R), kind, free) :- closure(block_u(I, R), _), seg_free(R).
variant(block_u(I, R), n, N) :- closure(block_u(I, R), _), block_of(I, _, N).
variant(block_u(I, R), x, X) :- closure(block_u(I, R), _), block_of(I, X, _).
site(block_u(I, R), R, final, 3) :- closure(block_u(I, R), _).
