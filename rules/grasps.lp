% grasps.lp -- a grasp holds a frame of an object to a frame of an end effector (translator/system.py).
%
% A grasp is no joint and never a tree edge: the object hangs on its own mounting (a free flyer) and
% every grasp is a cut of the tree, which loops.lp makes constraints. With O the object frame (the cut's
% "of" side) and W the end-effector frame ("wrt"):
%   weld:          the frames stay together, relative twist of O w.r.t. W zero: six constraints,
%                  the unit wrenches torque(x, y, z) and force(x, y, z) in O's axes;
%   point_contact: their origins stay together, O's origin has no velocity relative to W: three
%                  constraints, force(x, y, z) in O's axes (the relative rotation is free).
% Both hold exactly the directions they constrain (no redundancy: the constraint matrix is positive
% definite unless the arms are singular together), so the default solve is Cholesky (drivers.lp).
% The grasp's wrench is the constraint force on the object: sum of nu(K) d(K) over its constraints K,
%   grasp_wrench(G) = [torque; force] of the end effector on the object, O's axes, about O's origin.
%
% Inputs: grasp(G, Kind, O, W) (translator, facts.py).

% cut(G, O, W): grasp G, once both frames are reached from the root.
cut(G, O, W) :- grasp(G, _, O, W), depth(O, _), depth(W, _).
% FPK's check (loops.lp loop_check) of a grasp: [misalignment; gap] (weld), [0; gap] (point contact).
variant(loop_check(G), grasp, K) :- closure(loop_check(G), _), grasp(G, K, _, _).

% grasp_constrains(Kind, Dir): the unit wrenches (in O's axes) a grasp of that kind constrains.
grasp_constrains(weld, torque(D)) :- axis_index(D, _).
grasp_constrains(weld, force(D)) :- axis_index(D, _).
grasp_constrains(point_contact, force(D)) :- axis_index(D, _).

% grasp_row(K, G, Dir): constraint K = lc(G, Dir) of grasp G; drivers.lp solves them one direction at
% a time (loop_constraint), or grasp_blocks.lp a grasp's directions together.
grasp_row(lc(G, Dir), G, Dir) :- cut(G, _, _), active(drivers), grasp(G, K, _, _), grasp_constrains(K, Dir).
loop_constraint(K, G, Kind, Dir) :- grasp_row(K, G, Dir), grasp(G, Kind, _, _), not grasp_blocks.

% grasp_wrench(G): forward dynamics gives each grasp's wrench on the object beside qdd.
grasp_component(torque(x), tx). grasp_component(torque(y), ty). grasp_component(torque(z), tz).
grasp_component(force(x), fx).  grasp_component(force(y), fy).  grasp_component(force(z), fz).

grasp_fd(G) :- cut(G, _, _), grasp(G, _, _, _), constraints(_).
grasp_fd(G) :- cut(G, _, _), grasp(G, _, _, _), kkt_dynamics.          % policy_closed_chain.lp
% grasp_row_force(G, Dir, V, X): the force of G's row Dir is element X of V (kkt: policy_closed_chain.lp).
grasp_row_force(G, Dir, nu, X) :- grasp_row(K, G, Dir), cindex(K, X).
var(grasp_wrench(G), wrench, 6) :- grasp_fd(G).
closure(grasp_wrench(G), grasp_wrench) :- grasp_fd(G).
arg(grasp_wrench(G), C, elem(V, X)) :- closure(grasp_wrench(G), _), grasp_row_force(G, Dir, V, X),
                                       grasp_component(Dir, C).
arg(grasp_wrench(G), out, grasp_wrench(G)) :- closure(grasp_wrench(G), _).
variant(grasp_wrench(G), grasp, K) :- closure(grasp_wrench(G), _), grasp(G, K, _, _).
site(grasp_wrench(G), R, final, 2) :- closure(grasp_wrench(G), _), root_site(R), not kkt_dynamics.
site(grasp_wrench(G), R, kkt, 4) :- closure(grasp_wrench(G), _), root_site(R), kkt_dynamics.

output(grasp_wrench(G)) :- grasp_fd(G), solver(_, aba), not explicit_outputs.

% An object held only by grasps hangs on nothing: its frames are not connected to the root
% (traversal.lp disconnected); a grasp between two frames of one rigid segment constrains nothing
% (loops.lp cut_within_segment).
