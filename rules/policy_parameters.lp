% policy_parameters.lp -- parameters: folded | runtime.
%
%   folded (default): the segment inertias and the base acceleration are constants the generator folds
%          into the solver (static const arrays).
%   runtime: they are parameters: the solver reads them from a caller-owned array params[] (its layout
%          in the header), initialised from the model by <fn>_default_params(), so that an estimator
%          can update the dynamic parameters online without regenerating the solver. Everything that
%          reads a parameter reads it at run time (nothing downstream is folded).

policy_default(parameters, folded).
policy_value(parameters, folded).
policy_value(parameters, runtime).

% parameter(V): constant V becomes a runtime parameter.
parameter(inertia(R)) :- policy(parameters, runtime), constant(inertia(R), segment_inertia).
parameter(acc(R)) :- policy(parameters, runtime), constant(acc(R), base_acceleration(_)).
