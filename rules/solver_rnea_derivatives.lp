% solver_rnea_derivatives.lp -- inverse dynamics and its partial derivatives (derivatives.lp):
% tau, dtau/dq and dtau/dqd from q, qd, qdd and the base acceleration.
active(position) :- solver(_, rnea_derivatives).
active(velocity) :- solver(_, rnea_derivatives).
active(acceleration) :- solver(_, rnea_derivatives).
active(force) :- solver(_, rnea_derivatives).
active(derivatives) :- solver(_, rnea_derivatives).
output(tau(J)) :- solver(_, rnea_derivatives), not explicit_outputs, tree_joint(J).
output(dtau_dq) :- solver(_, rnea_derivatives), not explicit_outputs.
output(dtau_dqd) :- solver(_, rnea_derivatives), not explicit_outputs.
