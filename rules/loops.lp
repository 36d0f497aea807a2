% loops.lp -- kinematic loops: every joint the traversal did not take into the tree closes a loop.
%
% FPK: a runtime check per loop-closing joint J compares the pose of its two frames, each reached
% through the tree (each way around the cycle): loop_error(J) = [axis misalignment; gap], zero exactly
% when the loop closes (see dyn2b/loops.h).

% cut(J, Of, Wrt): loop-closing joint (or grasp, grasps.lp) J between its of frame and its wrt frame.
cut(J, Of, Wrt) :- loop_joint(J), joint_of(J, Of), joint_wrt(J, Wrt), depth(Of, _), depth(Wrt, _).

var(loop_error(J), loop_error, 6) :- cut(J, _, _).
closure(loop_check(J), loop_error) :- cut(J, _, _), active(position).
arg(loop_check(J), wrt, pose(W)) :- closure(loop_check(J), _), cut(J, _, W).
arg(loop_check(J), of, pose(O)) :- closure(loop_check(J), _), cut(J, O, _).
arg(loop_check(J), out, loop_error(J)) :- closure(loop_check(J), _).
variant(loop_check(J), kind, K) :- closure(loop_check(J), _), joint_kind(J, K).
variant(loop_check(J), axis, A) :- closure(loop_check(J), _), joint_axis(J, A).
variant(loop_check(J), sign, 1) :- closure(loop_check(J), _).

% The check runs once both frames are placed: after the deeper of the two segments.
loop_site(J, R) :- cut(J, O, W), seg(O, Ro), seg(W, Rw), seg_depth(Ro, Do), seg_depth(Rw, Dw), Do >= Dw, R = Ro.
loop_site(J, R) :- cut(J, O, W), seg(O, Ro), seg(W, Rw), seg_depth(Ro, Do), seg_depth(Rw, Dw), Do < Dw, R = Rw.
site(loop_check(J), R, outward, 10) :- closure(loop_check(J), _), loop_site(J, R).

output(loop_error(J)) :- solver(_, fpk), not explicit_outputs, cut(J, _, _).

% -- dynamics on a loop: every cut becomes constraints, solved by the hybrid-dynamics machinery ------
% For a one-DoF cut joint J moving frame O w.r.t. frame W, the relative acceleration must stay along
% the joint's motion: for each unit wrench d (in O's axes) orthogonal to S,
%   d . (a_O - X_OW a_W) = d . (v_O x (v_O - X_OW v_W))
% The "of" side carries d (constant in O's segment), the "wrt" side -X_WO^* d (it moves with the cut).
active(drivers) :- solver(_, aba), cut(_, _, _), not kkt_dynamics.     % kkt: policy_closed_chain.lp
cut_segments(J, Ro, Rw) :- cut(J, O, W), seg(O, Ro), seg(W, Rw).
error(cut_within_segment, J, R) :- cut_segments(J, R, R).

% constraint_directions(Kind, Axis, Dir): the unit wrenches [torque; force] a cut joint constrains.
constrained(revolute, Ax, torque(D)) :- axis_index(Ax, _), axis_index(D, _), D != Ax.
constrained(revolute, Ax, force(D)) :- axis_index(Ax, _), axis_index(D, _).
constrained(prismatic, Ax, torque(D)) :- axis_index(Ax, _), axis_index(D, _).
constrained(prismatic, Ax, force(D)) :- axis_index(Ax, _), axis_index(D, _), D != Ax.
error(cut_axis_not_principal, J, A) :- cut(J, _, _), joint_axis(J, A), A = dir(_), active(drivers).

% loop_constraint(K, J, Kind, Dir): constraint K = lc(J, Dir) of cut J (a joint's here, a grasp's in
% grasps.lp), solved by drivers.lp one direction at a time.
joint_loop_constraint(lc(J, Dir), J, K, Dir) :- cut(J, _, _), active(drivers), joint_kind(J, K),
                                                joint_axis(J, principal(Ax, _)), constrained(K, Ax, Dir).
loop_constraint(K, J, Kind, Dir) :- joint_loop_constraint(K, J, Kind, Dir).
% A joint cut may name more constraint directions than it removes (a planar loop in 3D); a grasp
% names exactly the ones it removes (grasps.lp).
redundant_loops :- joint_loop_constraint(_, _, _, _).

constant(cdir(K), loop_direction(Dir, O, Ro)) :- loop_constraint(K, J, _, Dir), cut(J, O, _), cut_segments(J, Ro, _).
var(cdir_wrt(K), wrench, 6) :- loop_constraint(K, _, _, _).

% cut_twist(J, Side, V): the twist of the cut's frame (a segment twist when the frame is a reference).
cut_twist(J, of, twist(O)) :- cut(J, O, _), segment_ref(O).
cut_twist(J, of, twist_frame(O)) :- cut(J, O, _), not segment_ref(O).
cut_twist(J, wrt, twist(W)) :- cut(J, _, W), segment_ref(W).
cut_twist(J, wrt, twist_frame(W)) :- cut(J, _, W), not segment_ref(W).

% The wrt side's direction: -X_{Rw<-O}^* d, from the poses of Rw and O w.r.t. the root.
closure(cut_direction(K), cut_direction) :- loop_constraint(K, _, _, _).
arg(cut_direction(K), dir, cdir_local(K)) :- closure(cut_direction(K), _).
arg(cut_direction(K), pose_seg, pose(Rw)) :- closure(cut_direction(K), _), loop_constraint(K, J, _, _), cut_segments(J, _, Rw).
arg(cut_direction(K), pose_of, pose(O)) :- closure(cut_direction(K), _), loop_constraint(K, J, _, _), cut(J, O, _).
arg(cut_direction(K), out, cdir_wrt(K)) :- closure(cut_direction(K), _).

% The velocity-product term of the cut joint, the constraint's right-hand side.
closure(cut_drift(K), cut_drift) :- loop_constraint(K, _, _, _).
arg(cut_drift(K), dir, cdir_local(K)) :- closure(cut_drift(K), _).
arg(cut_drift(K), pose_wrt, pose(W)) :- closure(cut_drift(K), _), loop_constraint(K, J, _, _), cut(J, _, W).
arg(cut_drift(K), pose_of, pose(O)) :- closure(cut_drift(K), _), loop_constraint(K, J, _, _), cut(J, O, _).
arg(cut_drift(K), twist_of, V) :- closure(cut_drift(K), _), loop_constraint(K, J, _, _), cut_twist(J, of, V).
arg(cut_drift(K), twist_wrt, V) :- closure(cut_drift(K), _), loop_constraint(K, J, _, _), cut_twist(J, wrt, V).
arg(cut_drift(K), out, elem(rhs, X)) :- closure(cut_drift(K), _), cindex(K, X).
var(cdir_local(K), wrench, 6) :- loop_constraint(K, _, _, _).
constant(cdir_local(K), loop_direction_local(Dir)) :- loop_constraint(K, _, _, Dir).

% Both run once the cut's frames are placed and moving (after the deeper segment), before the inward sweep.
site(cut_direction(K), R, outward, 11) :- closure(cut_direction(K), _), loop_constraint(K, J, _, _), loop_site(J, R).
site(cut_drift(K), R, outward, 11) :- closure(cut_drift(K), _), loop_constraint(K, J, _, _), loop_site(J, R).
