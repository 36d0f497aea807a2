% loops.lp -- kinematic loops: every joint the traversal did not take into the tree closes a loop.
%
% FPK: a runtime check per loop-closing joint J compares the pose of its two frames, each reached
% through the tree (each way around the cycle): loop_error(J) = [axis misalignment; gap], zero exactly
% when the loop closes (see dyn2b/loops.h).

% cut(J, Of, Wrt): loop-closing joint J between its of frame and its wrt frame.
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
