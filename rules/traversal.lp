% traversal.lp -- the kinematic tree: expansion frame -> link -> joint -> frame from the query's root.
%
% The frame graph has an undirected edge for every static pose (a PoseCoordinate between two frames,
% within a body or rigidly across bodies) and for every joint (between its two attachment frames).
% depth(F, D) is the minimal number of edges from the root; the tree edge into F is the minimal edge
% (term order) from a frame one layer up; every other edge is a back edge (its ends are an ancestor and
% a descendant) or a cross edge (otherwise). Minimal depth uses non-backtracking walks bounded by the
% number of frames, then #min in the next stratum: exact, stratified, and linear on trees.
%
% Inputs: frame/1, pose/3, pose_coord/3, query_root/2, and joints.lp's joint_of/2, joint_wrt/2.

% static_edge(X, Of, Wrt): X is a numerically known pose of frame Of w.r.t. frame Wrt.
static_edge(X, Of, Wrt) :- pose(X, Of, Wrt), pose_coord(_, X, _), frame(Of), frame(Wrt).

% step(From, To, E, Dir): walking edge E from frame From reaches frame To; Dir = fwd follows the
% edge's own direction (the pose of To w.r.t. From is the edge's pose), inv walks it backwards.
step(Wrt, Of, X, fwd) :- static_edge(X, Of, Wrt).
step(Of, Wrt, X, inv) :- static_edge(X, Of, Wrt).
step(Wrt, Of, J, fwd) :- joint_wrt(J, Wrt), joint_of(J, Of).
step(Of, Wrt, J, inv) :- joint_wrt(J, Wrt), joint_of(J, Of).

% root(F): the base frame named by the query; without one, every frame that no edge points into.
root(F) :- query_root(_, F).
has_query_root :- query_root(_, _).
child_frame(F) :- step(_, F, _, fwd).
root(F) :- frame(F), not has_query_root, not child_frame(F).
roots(N) :- N = #count{ F : root(F) }.
error(two_roots, F, N) :- root(F), roots(N), N > 1.
error(no_root, none, none) :- roots(0).
error(unknown_root, F, none) :- root(F), not frame(F).

frames(N) :- N = #count{ F : frame(F) }.

% walk(F, E, K): some non-backtracking walk from the root reaches F in K steps, arriving over edge E.
walk(R, none, 0) :- root(R), frame(R).
walk(T, E, K + 1) :- walk(F, E0, K), step(F, T, E, _), E != E0, frames(N), K < N.

% depth(F, D): minimal distance of frame F from the root.
depth(F, D) :- frame(F), walk(F, _, _), D = #min{ K : walk(F, _, K) }.

% tree_edge(E, From, To, Dir): E is the edge by which To is reached in the spanning tree.
tree_choice(To, E) :- depth(To, D), D > 0,
                      E = #min{ E1 : step(From, To, E1, _), depth(From, D - 1) }.
tree_edge(E, From, To, Dir) :- tree_choice(To, E), step(From, To, E, Dir), depth(To, D), depth(From, D - 1).

% parent(F, P): P is F's parent frame.
parent(F, P) :- tree_edge(_, P, F, _).
ancestor(F, P) :- parent(F, P).
ancestor(F, A) :- parent(F, P), ancestor(P, A).

% edge(E, A, B): E connects frames A and B (either direction), reached from the root.
edge(E, A, B) :- step(A, B, E, _), depth(A, _), depth(B, _).
in_tree(E) :- tree_edge(E, _, _, _).

% edge_class(E, C): C = tree | back | cross for every edge reached by the traversal.
edge_class(E, tree) :- in_tree(E).
edge_class(E, back) :- edge(E, A, B), not in_tree(E), ancestor(B, A).
edge_class(E, back) :- edge(E, A, A), not in_tree(E).
related(E) :- edge(E, A, B), ancestor(B, A).
related(E) :- edge(E, A, A).
edge_class(E, cross) :- edge(E, _, _), not in_tree(E), not related(E).

% leaf(F): no child frames; branch(F): more than one child frame.
has_child(F) :- parent(_, F).
leaf(F) :- depth(F, _), not has_child(F).
branch(F) :- depth(F, _), #count{ C : parent(C, F) } > 1.

% Every frame must be reachable from the root.
error(disconnected, F, none) :- frame(F), root(_), not depth(F, _).
