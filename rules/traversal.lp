% traversal.lp -- the kinematic tree: expansion frame -> link -> joint -> frame from the query's root.
%
% Frames are connected by static edges (a PoseCoordinate between two frames, within a body or rigidly
% across bodies) and by joints. Frames connected by static edges form a rigid cluster (a segment); the
% traversal walks clusters over joints: depth(F, D) is the minimal number of joints from the root to
% F's cluster. Into every cluster but the root's, the tree joint is the minimal joint (term order) from
% a cluster one layer up; it enters the cluster at its entry frame, from which the cluster's frames are
% reached over a spanning tree of static edges (static_depth: minimal number of static edges).
% Every other edge closes a loop: a back edge (its ends are an ancestor and a descendant in the frame
% tree) or a cross edge (otherwise). Minimal distances use non-backtracking walks bounded by the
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
static_step(A, B, X, D) :- step(A, B, X, D), static_edge(X, _, _).
joint_step(A, B, J, D) :- step(A, B, J, D), joint(J).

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

% rigid(A, B): frames A and B are connected by static edges (their cluster); cluster(F, C): the
% cluster of F is named by its minimal frame C.
rigid(F, F) :- frame(F).
rigid(A, C) :- rigid(A, B), static_step(B, C, _, _).
cluster(F, C) :- frame(F), C = #min{ G : rigid(F, G) }.

% cluster_step(C1, C2, J): joint J leads from cluster C1 to cluster C2.
cluster_step(C1, C2, J) :- joint_step(A, B, J, _), cluster(A, C1), cluster(B, C2), C1 != C2.
clusters(N) :- N = #count{ C : cluster(_, C) }.

% cwalk(C, J, K): a non-backtracking walk over joints from the root's cluster reaches C in K joints.
cwalk(C, none, 0) :- root(R), frame(R), cluster(R, C).
cwalk(C2, J, K + 1) :- cwalk(C1, J0, K), cluster_step(C1, C2, J), J != J0, clusters(N), K < N.
cluster_depth(C, D) :- cwalk(C, _, _), D = #min{ K : cwalk(C, _, K) }.

% entry(C, F, J, P, Dir): the tree joint J enters cluster C at frame F from frame P (Dir as in step).
cluster_tree_joint(C, J) :- cluster_depth(C, D), D > 0,
                            J = #min{ J1 : cluster_step(C1, C, J1), cluster_depth(C1, D - 1) }.
entry(C, F, J, P, Dir) :- cluster_tree_joint(C, J), joint_step(P, F, J, Dir), cluster(F, C),
                          cluster(P, Cp), cluster_depth(C, D), cluster_depth(Cp, D - 1).
entry_frame(F) :- entry(_, F, _, _, _).
entry_frame(R) :- root(R), frame(R).

% depth(F, D): the number of joints between the root and frame F.
depth(F, D) :- cluster(F, C), cluster_depth(C, D).

% swalk(F, X, K): within its cluster, F is K static edges from the cluster's entry frame.
swalk(F, none, 0) :- entry_frame(F), depth(F, _).
swalk(T, X, K + 1) :- swalk(F, X0, K), static_step(F, T, X, _), X != X0, frames(N), K < N.
static_depth(F, D) :- swalk(F, _, _), D = #min{ K : swalk(F, _, K) }.

% tree_edge(E, From, To, Dir): E is the edge by which To is reached in the spanning tree of frames.
tree_edge(J, P, F, Dir) :- entry(_, F, J, P, Dir).
static_choice(F, X) :- static_depth(F, D), D > 0,
                       X = #min{ X1 : static_step(P, F, X1, _), static_depth(P, D - 1) }.
tree_edge(X, P, F, Dir) :- static_choice(F, X), static_step(P, F, X, Dir), static_depth(F, D),
                           static_depth(P, D - 1).

% parent(F, P): P is F's parent frame.
parent(F, P) :- tree_edge(_, P, F, _).

% edge(E, A, B): E connects frames A and B (either direction), reached from the root.
edge(E, A, B) :- step(A, B, E, _), depth(A, _), depth(B, _).
in_tree(E) :- tree_edge(E, _, _, _).

% ancestor(F, A): A is an ancestor of F, for the ends F of loop-closing edges only (the whole relation
% would be quadratic in a chain's length).
loop_end(B) :- edge(E, _, B), not in_tree(E).
ancestor(F, P) :- loop_end(F), parent(F, P).
ancestor(F, A) :- ancestor(F, P), parent(P, A).

% edge_class(E, C): C = tree | back | cross for every edge reached by the traversal.
edge_class(E, tree) :- in_tree(E).
related(E) :- edge(E, A, B), ancestor(B, A).
related(E) :- edge(E, A, A).
edge_class(E, back) :- edge(E, _, _), not in_tree(E), related(E).
edge_class(E, cross) :- edge(E, _, _), not in_tree(E), not related(E).

% leaf(F): no child frames; branch(F): more than one child frame.
has_child(F) :- parent(_, F).
leaf(F) :- depth(F, _), not has_child(F).
branch(F) :- depth(F, _), #count{ C : parent(C, F) } > 1.

% Every frame must be reachable from the root.
error(disconnected, F, none) :- frame(F), root(_), not depth(F, _).
