% solver_gravity.lp -- generalized gravity g(q): RNEA (force.lp) at rest, qd = qdd = 0.
% At rest every twist is zero: they are constants of the query, no velocity sweep is built.
active(position) :- solver(_, gravity).
active(acceleration) :- solver(_, gravity).
active(force) :- solver(_, gravity).
needs_rel :- solver(_, gravity).
constant(qd(J), zero) :- solver(_, gravity), tree_joint(J).
constant(qdd(J), zero) :- solver(_, gravity), tree_joint(J).
constant(twist(R), zero) :- solver(_, gravity), segment_ref(R), not root(R).
output(tau(J)) :- solver(_, gravity), not explicit_outputs, tree_joint(J), not follower(J).
