% A synthetic closure program following kinlog's conventions (closure/arg/reads/writes/order).
role(scale, x, in).
role(scale, y, out).
role(add, x, in).
role(add, z, in).
role(add, y, out).
closure(C, Op) :- task(C, Op, _, _).
arg(C, R, V) :- task(C, _, R, V).
reads(C, V) :- closure(C, Op), arg(C, R, V), role(Op, R, in).
writes(C, V) :- closure(C, Op), arg(C, R, V), role(Op, R, out).
output(V) :- wanted(V).
needed(V) :- output(V).
needed_closure(C) :- writes(C, V), needed(V).
needed(V) :- needed_closure(C), reads(C, V).
written(V) :- needed_closure(C), writes(C, V).
input(V) :- needed(V), not written(V), not constant(V, _).
var(V, scalar, 1) :- needed(V).
level(C, L) :- needed_closure(C), stage(C, L).
order(C, 1, L, 1) :- level(C, L).
