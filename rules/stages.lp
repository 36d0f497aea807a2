% stages.lp -- which inputs every needed closure depends on, and the split of the schedule it allows.
%
%   depends(X, K): closure or variable X depends on input class K, over reads and writes:
%     K = q (joint positions), qd (joint velocities), other (torques, accelerations, driver inputs)
%   a closure that depends on q alone (or on constants only) may run at the rate q changes:
%     stage(C, update)  -- <fn>_update(q, cache): poses, articulated inertias, their factorizations
%     stage(C, solve)   -- <fn>(cache, inputs, out): everything that depends on qd or the other inputs
% The split is made only when a policy asks for it (split_schedule, from policy_<name>.lp); without one
% every closure is in the one function. Variables an update closure writes and a solve
% closure reads live in the caller-owned cache.

% (derived only for a split: nothing here costs a solver without one)
input_class(V, q) :- split_schedule, input(V), var(V, joint_position, _).
input_class(V, qd) :- split_schedule, input(V), var(V, joint_velocity, _).
input_class(V, other) :- split_schedule, input(V), var(V, Kind, _), Kind != joint_position, Kind != joint_velocity.

depends(V, K) :- input_class(V, K).
depends(C, K) :- needed_closure(C), reads(C, V), depends(V, K).
depends(V, K) :- needed_closure(C), writes(C, V), depends(C, K).
% the writers of one variable share its classes (a zeroing closure runs where its accumulators do)
depends(C, K) :- needed_closure(C), writes(C, V), depends(V, K).
% Runtime parameters (policy_parameters.lp) are constants to these rules: read at the update as well as
% at the solve, so a parameter change takes effect at the next update.

rate_dependent(C) :- depends(C, qd).
rate_dependent(C) :- depends(C, other).

% stage(C, S): closure C runs in stage S (update or solve) of a split schedule.
stage(C, update) :- split_schedule, needed_closure(C), not rate_dependent(C).
stage(C, solve) :- split_schedule, needed_closure(C), rate_dependent(C).

% cached(V): V is written at the update and read by the solve: a member of the cache struct.
update_writes(V) :- stage(C, update), writes(C, V).
solve_reads(V) :- stage(C, solve), reads(C, V).
cached(V) :- update_writes(V), solve_reads(V), local(V).

% A variable both stages write would be half stale: an error naming it (the closures must be split).
solve_writes(V) :- stage(C, solve), writes(C, V).
error(split_write, V, none) :- update_writes(V), solve_writes(V).
error(split_output, V, none) :- update_writes(V), output(V).
