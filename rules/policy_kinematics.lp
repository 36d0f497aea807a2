% policy_kinematics.lp -- kinematics: recomputed | cached.
%
%   recomputed (default): every call computes the poses from q.
%   cached: the solver splits along stages.lp's dependency classes: <fn>_update(q, cache) computes
%           everything that depends on q alone (the poses, the forward position kinematics), and
%           <fn>(cache, ...) the twists, accelerations and forces, reusing them at the same q.

policy_default(kinematics, recomputed).
policy_value(kinematics, recomputed).
policy_value(kinematics, cached).

split_schedule :- policy(kinematics, cached).
