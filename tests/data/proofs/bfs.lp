% BFS depth layered by `not` on earlier layers: locally (not predicate-) stratified.
adj(X, Y) :- edge(X, Y).
adj(X, Y) :- edge(Y, X).
nodes(N) :- N = #count{ X : node(X) }.
reached(R, 0) :- root(R).
reached(Y, K + 1) :- reached(X, K), adj(X, Y), not seen(Y, K), nodes(N), K < N.
seen(Y, K) :- reached(Y, J), reached(_, K), J <= K.
depth(X, K) :- reached(X, K).
