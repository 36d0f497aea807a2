% Transitive closure with recursion (explainer/checker test program).
path(X, Y) :- edge(X, Y).
path(X, Z) :- path(X, Y), edge(Y, Z).
