% solver_nle.lp -- nonlinear effects h(q, qd) = C(q, qd) qd + g(q): RNEA (force.lp) with qdd = 0.
% The zero accelerations are constants of the query, so the same closures compute h; no second copy.
active(position) :- solver(_, nle).
active(velocity) :- solver(_, nle).
active(acceleration) :- solver(_, nle).
active(force) :- solver(_, nle).
constant(qdd(J), zero) :- solver(_, nle), tree_joint(J).
output(tau(J)) :- solver(_, nle), not explicit_outputs, tree_joint(J), not follower(J).
