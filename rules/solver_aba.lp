% solver_aba.lp -- forward dynamics: joint accelerations from q, qd, tau and the base acceleration.
active(position) :- solver(_, aba).
active(velocity) :- solver(_, aba).
active(articulated) :- solver(_, aba).
output(qdd(J)) :- solver(_, aba), not explicit_outputs, tree_joint(J).
