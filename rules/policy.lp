% policy.lp -- computational policies chosen in the query (kl:policy).
%
% A policy picks one of several computations of the same result (what is cached, how a system is
% solved). Each policy is one file, rules/policy_<name>.lp, which declares its values and its default
% (the default behaviour); the policy's choice then selects different closures or splits the schedule.
%
% Inputs: query_policy(Q, P, Name, Value): policy node P of query Q chooses Value for Name.

% policy_default(Name, Value): Name's value when the query chooses none (policy_<name>.lp).
% policy_value(Name, Value): Value is one of Name's values (policy_<name>.lp).

% policy(Name, Value): the policy in force.
chosen(N) :- query_policy(_, _, N, _).
policy(N, V) :- query_policy(_, _, N, V).
policy(N, V) :- policy_default(N, V), not chosen(N).

% A policy the rules do not know, a value it does not have, or two values for one name is an error
% naming the policy node.
known_policy(N) :- policy_default(N, _).
error(unknown_policy, P, N) :- query_policy(_, P, N, _), not known_policy(N).
error(unknown_policy_value, P, V) :- query_policy(_, P, N, V), known_policy(N), not policy_value(N, V).
error(conflicting_policy, P1, N) :- query_policy(_, P1, N, V1), query_policy(_, P2, N, V2), V1 != V2, P1 < P2.
