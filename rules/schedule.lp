% schedule.lp -- the order of the needed closures.
%
% Closures run in sweeps: outward (root to leaves), inward (leaves to root), a final outward
% sweep (forward dynamics' accelerations), then the interface's conversions (interface.lp). Within a sweep,
% segments are visited by depth (increasing outward, decreasing inward) and, within a segment, by
% the step rank of the closure; the closure's name breaks ties. The adapter sorts these keys into the
% dense schedule index; the invariant (every read is an input, a constant, or written by every one of
% its writers earlier) is verified by tests and by the proof checker.

% sweep(Name, Rank, Dir): the closures sited in sweep Name run Rank-th; Dir says how its segments are
% visited: out by increasing depth, in by decreasing depth, flat all at one level, after the last level
% (a fold once every segment of the sweep's rank is done). The derivatives' sweeps (derivatives.lp,
% minverse.lp) follow the dynamics', then the closed-chain solve (policy_closed_chain.lp); the interface's
% conversions (interface.lp) come last, after every value they show is computed.
sweep(outward, 1, out; inward, 2, in; final, 3, out; fold, 3, after; interface, 100, flat;
      d_outward, 4, out; d_inward, 5, in; d_final, 6, out; d_product, 7, out; kkt, 8, out).
max_seg_depth(M) :- M = #max{ D : seg_depth(_, D) }.

% order(C, Sweep, Level, Rank): the sort key of needed closure C.
order(C, S, D, K) :- needed_closure(C), site(C, R, W, K), sweep(W, S, out), seg_depth(R, D).
order(C, S, M - D, K) :- needed_closure(C), site(C, R, W, K), sweep(W, S, in), seg_depth(R, D), max_seg_depth(M).
order(C, S, 0, K) :- needed_closure(C), site(C, _, W, K), sweep(W, S, flat).
order(C, S, M + 1, K) :- needed_closure(C), site(C, _, W, K), sweep(W, S, after), max_seg_depth(M).

has_order(C) :- order(C, _, _, _).
error(unscheduled, C, none) :- needed_closure(C), not has_order(C).
