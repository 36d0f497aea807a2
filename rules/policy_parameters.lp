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
% The base acceleration is a parameter in the interface's order, [linear; angular] (interface.lp):
% base_acc(R), which the sweeps read as acc(R) in dyn2b's order, swapped at every call.
runtime_base(R) :- policy(parameters, runtime), root(R), segment_ref(R), base_acceleration(_, _).
var(base_acc(R), acceleration, 6) :- runtime_base(R).
constant(base_acc(R), base_acceleration_iface(A)) :- runtime_base(R), base_acceleration(_, A).
parameter(base_acc(R)) :- runtime_base(R).
closure(base_acc_in(R), screw_swap) :- runtime_base(R).
arg(base_acc_in(R), in, base_acc(R)) :- runtime_base(R).
arg(base_acc_in(R), out, acc(R)) :- runtime_base(R).
site(base_acc_in(R), R, outward, 0) :- runtime_base(R).
