%* Aggregates over a lower stratum:
   #count, #max, #min, #sum, bounds on both sides. *%
#const big = 10.
degree(X, N) :- node(X), N = #count{ Y : edge(X, Y) }.
maxdeg(M) :- M = #max{ N, X : degree(X, N) }.
mindeg(M) :- #min{ N : degree(_, N) } = M.
weight(S) :- S = #sum{ W, X, Y : edge(X, Y), w(X, Y, W) }.
hub(X) :- node(X), #count{ Y : edge(X, Y) } >= 2.
small(X) :- node(X), 1 < #count{ Y : edge(X, Y); Y : edge(Y, X) }, big > 3.
lonely(X) :- node(X), 0 = #count{ Y : edge(X, Y) }.
none(M) :- M = #min{ N : degree(_, N), N > 100 }.
div(X / 2, X \ 2, -X / 2, -X \ 2) :- w(_, _, X).
