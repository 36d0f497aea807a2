% demand.lp -- the query's outputs select the closures they need; nothing else is emitted.
%
% output(V): the query asks for variable V (explicit kl:pose-of / twist-of / acceleration-of /
% torque-of, or the solver's defaults from solver_<name>.lp).

output(pose(F)) :- wants(_, pose, F), seg(F, _).
output(twist(F)) :- wants(_, twist, F), segment_ref(F).
output(twist_frame(F)) :- wants(_, twist, F), seg(F, R), F != R.
output(acc(F)) :- wants(_, acceleration, F), segment_ref(F).
output(acc_frame(F)) :- wants(_, acceleration, F), seg(F, R), F != R, not frame_root.
output(tau(J)) :- wants(_, torque, J), tree_joint(J), not follower(J).
explicit_outputs :- wants(_, _, _).
explicit_outputs :- wants_output(_, _).
% wants_output(Q, N): the query names output N of its solver (kl:output); named_output(S, N): solver S has it.
error(unknown_named_output, Q, N) :- wants_output(Q, N), solver(Q, S), not named_output(S, N).

% An output the robot does not have is an error naming it.
error(unknown_output, E, K) :- wants(_, K, E), K != torque, not seg(E, _).
error(unknown_output, E, torque) :- wants(_, torque, E), not tree_joint(E).
error(unsupported_output, E, acceleration) :- wants(_, acceleration, E), seg(E, R), E != R, frame_root.

% named(F): the model gives frame F a name (Pinocchio's frames, as the importers name them); a solver's
% default outputs are of its named frames when the model names any, else of all its frames.
named(F) :- frame_name(F, _, _).
has_names :- named(_).
default_frame(F) :- seg(F, _), named(F).
default_frame(F) :- seg(F, _), not has_names.

% needed(V) / needed_closure(C): backward closure over writes/reads from the outputs.
needed(V) :- output(V).
needed_closure(C) :- writes(C, V), needed(V).
needed(V) :- needed_closure(C), reads(C, V).
needed(V) :- needed_closure(C), writes(C, V).    % side outputs must be declared too

% Roles of the needed variables.
written(V) :- needed_closure(C), writes(C, V).
input(V) :- needed(V), not written(V), not constant(V, _).
local(V) :- written(V), not output(V).
is_constant(V) :- constant(V, _).
error(no_producer, V, none) :- output(V), not written(V), not is_constant(V).
