% grasp_inverse.lp -- inverse dynamics of a grasped object: the joint torques for a desired motion.
%
% A grasped object (grasps.lp) hangs on a free flyer nothing drives: the grasps carry it. RNEA's
% outward sweep gives the wrench its motion needs, w = I a + v x* I v (gravity in a), at the object's
% segment Ro (a leaf: the object has no child segments). The grasps share it (the minimum-norm
% distribution, plus the internal wrenches the caller asks for),
%   lambda = G^+ w + (I - G^+ G) lambda_int        G: each grasp's wrench (O's axes) moved to Ro
% with lambda_int = grasp_internal(G) per grasp (an input: e.g. a squeeze; its part that would move
% the object is projected out), and what they cannot carry stays: w -= G lambda (the object joint's
% tau: zero when the grasps can carry the motion, e.g. the torque about the line through two point
% contacts otherwise). Each grasp's wrench on the object reacts on its end effector's segment Rw:
%   wrench(Rw) += X_{Rw<-O}^* lambda(G)
% before the inward sweep, so the arms' torques hold the object. G, G^+ and I - G^+ G are constants of
% the model (the grasp frames are fixed in the object's segment); a point contact carries no torque.
% grasp_wrench(G) is an output, as in forward dynamics.
%
% Inputs: grasp(G, Kind, O, W) (translator), solver_rnea.lp, force.lp.

% grasp_id(G, Ro, Rw): inverse dynamics holds the object segment Ro by grasp G on segment Rw.
grasp_id(G, Ro, Rw) :- cut(G, O, W), grasp(G, _, O, W), solver(_, rnea), seg(O, Ro), seg(W, Rw).
grasp_object(Ro) :- grasp_id(_, Ro, _).
grasp_count(Ro, N) :- grasp_object(Ro), N = #count{ G : grasp_id(G, Ro, _) }.
grasp_slot(G, Ro, X) :- grasp_id(G, Ro, _), X = #count{ G2 : grasp_id(G2, Ro, _), G2 < G }.

% The object must be a free body the arms carry, met by the outward sweep before their end effectors.
has_child_segment(R) :- seg_parent(_, R).
error(grasp_object_fixed, G, Ro) :- grasp_id(G, Ro, _), not seg_free(Ro).
error(grasp_object_not_leaf, G, Ro) :- grasp_id(G, Ro, _), seg_free(Ro), has_child_segment(Ro).
error(grasp_object_deeper, G, Rw) :- grasp_id(G, Ro, Rw), seg_depth(Ro, Do), seg_depth(Rw, Dw), Do > Dw.

role(grasp_gather, in, in).       role(grasp_gather, out, out).
role(grasp_distribute, map, in).  role(grasp_distribute, internal, in).
role(grasp_distribute, wrench, acc). role(grasp_distribute, out, out).
role(grasp_scatter, in, in).      role(grasp_scatter, out, out).
role(grasp_reaction, pose_seg, in). role(grasp_reaction, pose_of, in).
role(grasp_reaction, wrench, in). role(grasp_reaction, out, acc).

var(grasp_internal(G), wrench, 6) :- grasp_id(G, _, _).
var(grasp_wrench(G), wrench, 6) :- grasp_id(G, _, _).
var(grasp_internals(Ro), wrench_list, 6 * N) :- grasp_count(Ro, N).
var(grasp_wrenches(Ro), wrench_list, 6 * N) :- grasp_count(Ro, N).
var(grasp_map(Ro), grasp_map, 36 * N * N + 72 * N) :- grasp_count(Ro, N).
constant(grasp_map(Ro), grasp_map(Ro)) :- grasp_object(Ro).

% The internal wrenches into one list, the distribution, the wrenches out of it.
closure(grasp_gather(G), grasp_gather) :- grasp_id(G, _, _).
arg(grasp_gather(G), in, grasp_internal(G)) :- closure(grasp_gather(G), _).
arg(grasp_gather(G), out, elem(grasp_internals(Ro), 6 * X)) :- closure(grasp_gather(G), _), grasp_slot(G, Ro, X).

closure(grasp_distribute(Ro), grasp_distribute) :- grasp_object(Ro).
arg(grasp_distribute(Ro), map, grasp_map(Ro)) :- closure(grasp_distribute(Ro), _).
arg(grasp_distribute(Ro), internal, grasp_internals(Ro)) :- closure(grasp_distribute(Ro), _).
arg(grasp_distribute(Ro), wrench, wrench(Ro)) :- closure(grasp_distribute(Ro), _).
arg(grasp_distribute(Ro), out, grasp_wrenches(Ro)) :- closure(grasp_distribute(Ro), _).
variant(grasp_distribute(Ro), n, N) :- closure(grasp_distribute(Ro), _), grasp_count(Ro, N).

closure(grasp_scatter(G), grasp_scatter) :- grasp_id(G, _, _).
arg(grasp_scatter(G), in, elem(grasp_wrenches(Ro), 6 * X)) :- closure(grasp_scatter(G), _), grasp_slot(G, Ro, X).
arg(grasp_scatter(G), out, grasp_wrench(G)) :- closure(grasp_scatter(G), _).

closure(grasp_reaction(G), grasp_reaction) :- grasp_id(G, _, _).
arg(grasp_reaction(G), pose_seg, pose(Rw)) :- closure(grasp_reaction(G), _), grasp_id(G, _, Rw).
arg(grasp_reaction(G), pose_of, pose(O)) :- closure(grasp_reaction(G), _), grasp(G, _, O, _).
arg(grasp_reaction(G), wrench, grasp_wrench(G)) :- closure(grasp_reaction(G), _).
arg(grasp_reaction(G), out, wrench(Rw)) :- closure(grasp_reaction(G), _), grasp_id(G, _, Rw).

% After the object's body wrench (force.lp rank 5), before any inward accumulation; the reaction at
% the end effector's segment, which the outward sweep meets at the object's depth or later.
site(grasp_gather(G), Ro, outward, 7) :- closure(grasp_gather(G), _), grasp_id(G, Ro, _).
site(grasp_distribute(Ro), Ro, outward, 8) :- closure(grasp_distribute(Ro), _).
site(grasp_scatter(G), Ro, outward, 9) :- closure(grasp_scatter(G), _), grasp_id(G, Ro, _).
site(grasp_reaction(G), Rw, outward, 10) :- closure(grasp_reaction(G), _), grasp_id(G, _, Rw).

output(grasp_wrench(G)) :- grasp_id(G, _, _), not explicit_outputs.
