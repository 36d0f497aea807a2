% Pools and intervals: one rule per choice, in heads and in positive body atoms.
step(0..4).
kind(a; b; c).
pair(1, x; 2, y).
next(X, X + 1) :- step(X), step(X + 1).
reach(X) :- start(X).
reach(Y) :- reach(X), next(X, Y).
tagged(K, X) :- kind(K), reach(X), pick(X, (a; b)), pick(X, K).
good(X; X + 10) :- reach(X), pair(X, (x; y)).
missing(K) :- kind(K), not seen(K).
seen(a).
