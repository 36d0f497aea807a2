% policy_constraint_solve.lp -- constraint_solve: auto | cholesky | damped(lambda) | svd(tol)
% (hybrid dynamics' acceleration constraints, drivers.lp, and closed loops, loops.lp).
%
% The constraint forces solve L nu = b (L = A D^-1 A^T in constraint space, symmetric positive
% semi-definite; singular when the constraints are dependent, e.g. a stretched arm under a full
% Cartesian constraint, or a four-bar at its dead point).
%   auto (default): Cholesky without joint loops (NaN when it fails; grasps name independent constraints),
%        minimum-norm least squares (LAPACK dgelss) when a joint closes a loop (loops.lp redundant_loops).
%   cholesky(rtol = 1e-12): Cholesky; a pivot not above rtol times L's largest diagonal entry stops it,
%        nu = 0 (the constraints are not enforced) and the output solve_status says which pivot failed.
%   damped(lambda): nu = (L^T L + lambda^2 I)^-1 L^T b, damped least squares.
%   svd(tol): truncated SVD; singular values below tol times the largest are cut, solve_status counts them.
% dyn2b/solve_policy.h has the kernels. Every explicit choice adds the output solve_status.

policy_default(constraint_solve, auto).
policy_value(constraint_solve, auto).
policy_value(constraint_solve, cholesky).
policy_value(constraint_solve, damped).
policy_value(constraint_solve, svd).

explicit_solve(M) :- policy(constraint_solve, M), M != auto.
explicit_solve_chosen :- explicit_solve(_).

% solve_parameter: lambda, tol or rtol: the query's kl:policy-parameter, cholesky's 1e-12 without one.
var(solve_parameter, policy_parameter, 1) :- explicit_solve(_).
constant(solve_parameter, policy_parameter(P)) :- query_policy(_, P, constraint_solve, _), policy_parameter(P).
has_solve_parameter :- query_policy(_, P, constraint_solve, _), policy_parameter(P).
% literal(X): the constant is the decimal number X (a string: the rules have no floating-point numbers)
constant(solve_parameter, literal("1e-12")) :- explicit_solve(cholesky), not has_solve_parameter.
error(policy_parameter_missing, P, M) :- query_policy(_, P, constraint_solve, M), explicit_solve(M), M != cholesky,
                                          not policy_parameter(P).

% solve_status: 0 when solved; see above.
var(solve_status, solve_status, 1) :- explicit_solve(_), constraints(_).
output(solve_status) :- explicit_solve(_), constraints(_).

closure(constraint_solve_policy, constraint_solve_policy) :- constraints(_), explicit_solve(_).
arg(constraint_solve_policy, lmat, lmat) :- closure(constraint_solve_policy, _).
arg(constraint_solve_policy, evec, evec) :- closure(constraint_solve_policy, _).
arg(constraint_solve_policy, rhs, rhs) :- closure(constraint_solve_policy, _).
arg(constraint_solve_policy, param, solve_parameter) :- closure(constraint_solve_policy, _).
arg(constraint_solve_policy, out, nu) :- closure(constraint_solve_policy, _).
arg(constraint_solve_policy, status, solve_status) :- closure(constraint_solve_policy, _).
variant(constraint_solve_policy, m, M) :- closure(constraint_solve_policy, _), constraints(M).
variant(constraint_solve_policy, method, X) :- closure(constraint_solve_policy, _), explicit_solve(X).
site(constraint_solve_policy, R, final, 1) :- closure(constraint_solve_policy, _), root_site(R).
