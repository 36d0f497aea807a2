% policy_drivers.lp -- drivers: final | eager (hybrid dynamics, drivers.lp): where an external wrench's
% contribution enters the sweeps.
%
%   final (default, today's): every external wrench is propagated inward on its own (drivers.lp's list
%          entries d(I, R)), projected at each segment it reaches, and joins the joint accelerations only
%          through ut(R) = u(R) + sum sd(I, R), which the final sweep reads:
%            d(I, s_I) = fext;  d(I, Rp) = X^-* (d - U D^-1 sd);  sd = S^T d;  ut(R) += sd(I, R)
%   eager: as soon as it is known: at the outward sweep the wrench is taken off its segment's bias force,
%            pA(s_I) -= fext (as fseg, external.lp)
%          and the articulated-body recursion carries it inward with pA (u = tau - S^T pA already holds
%          S^T fext; pA(Rp) += X* (pA + Ia c + U u / D) the rest): no per-driver propagation, ut(R) = u(R).
% Both give the same accelerations. A constraint's force is known only after the solve at the root, so
% the constraint drivers enter at the final sweep under either policy (uc, drivers.lp).

policy_default(drivers, final).
policy_value(drivers, final).
policy_value(drivers, eager).

drivers_eager :- policy(drivers, eager).

% pA(s_K) -= fseg(K), after the segment's bias force (articulated.lp rank 5, its split part rank 6) and
% the wrench's conversion (external.lp rank 6)
eager_driver(K, R) :- hd_driver(K, external_wrench, _, R), seg_parent(R, _), drivers_eager.
closure(driver_bias(K), wrench_subtract) :- eager_driver(K, _).
arg(driver_bias(K), in, fseg(K)) :- eager_driver(K, _).
arg(driver_bias(K), out, pa(R)) :- eager_driver(K, R).
site(driver_bias(K), R, outward, 8) :- eager_driver(K, R).
