% solver_rnea.lp -- inverse dynamics: joint torques from q, qd, qdd and the base acceleration.
active(position) :- solver(_, rnea).
active(velocity) :- solver(_, rnea).
active(acceleration) :- solver(_, rnea).
active(force) :- solver(_, rnea).
output(tau(J)) :- solver(_, rnea), not explicit_outputs, tree_joint(J), not follower(J).
