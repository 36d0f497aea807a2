% schedule.lp -- the order of the needed closures.
%
% Closures run in sweeps: outward (root to leaves), inward (leaves to root), a final outward
% sweep (forward dynamics' accelerations), then the interface's conversions (interface.lp). Within a sweep,
% segments are visited by depth (increasing outward, decreasing inward) and, within a segment, by
% the step rank of the closure; the closure's name breaks ties. The adapter sorts these keys into the
% dense schedule index; the invariant (every read is an input, a constant, or written by every one of
% its writers earlier) is verified by tests and by the proof checker.

sweep_rank(outward, 1).
sweep_rank(inward, 2).
sweep_rank(final, 3).
sweep_rank(interface, 4).
max_seg_depth(M) :- M = #max{ D : seg_depth(_, D) }.

% order(C, Sweep, Level, Rank): the sort key of needed closure C.
order(C, S, D, K) :- needed_closure(C), site(C, R, outward, K), sweep_rank(outward, S), seg_depth(R, D).
order(C, S, D, K) :- needed_closure(C), site(C, R, final, K), sweep_rank(final, S), seg_depth(R, D).
order(C, S, 0, K) :- needed_closure(C), site(C, _, interface, K), sweep_rank(interface, S).
order(C, S, M - D, K) :- needed_closure(C), site(C, R, inward, K), sweep_rank(inward, S),
                         seg_depth(R, D), max_seg_depth(M).

has_order(C) :- order(C, _, _, _).
error(unscheduled, C, none) :- needed_closure(C), not has_order(C).
