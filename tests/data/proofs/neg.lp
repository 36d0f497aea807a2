% Negation over a lower stratum.
reach(X) :- start(X).
reach(Y) :- reach(X), edge(X, Y).
unreached(X) :- node(X), not reach(X).
isolated(X) :- node(X), not edge(X, _), not edge(_, X).
