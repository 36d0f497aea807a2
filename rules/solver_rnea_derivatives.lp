% solver_rnea_derivatives.lp -- inverse dynamics and its partial derivatives (derivatives.lp):
% tau, dtau/dq and dtau/dqd from q, qd, qdd and the base acceleration; on request (kl:output) any of
% them and M = dtau/dqdd, the joint-space inertia matrix (the CRBA's, composite.lp: full, symmetric).
active(position) :- solver(_, rnea_derivatives).
active(velocity) :- solver(_, rnea_derivatives).
active(acceleration) :- solver(_, rnea_derivatives).
active(force) :- solver(_, rnea_derivatives).
active(derivatives) :- solver(_, rnea_derivatives).
output(tau(J)) :- solver(_, rnea_derivatives), not explicit_outputs, tree_joint(J).
output(dtau_dq) :- solver(_, rnea_derivatives), not explicit_outputs.
output(dtau_dqd) :- solver(_, rnea_derivatives), not explicit_outputs.
named_output(rnea_derivatives, tau).  named_output(rnea_derivatives, dtau_dq).
named_output(rnea_derivatives, dtau_dqd).  named_output(rnea_derivatives, mass_matrix).
output(tau(J)) :- solver(Q, rnea_derivatives), wants_output(Q, tau), tree_joint(J).
output(dtau_dq) :- solver(Q, rnea_derivatives), wants_output(Q, dtau_dq).
output(dtau_dqd) :- solver(Q, rnea_derivatives), wants_output(Q, dtau_dqd).
output(mass_matrix) :- solver(Q, rnea_derivatives), wants_output(Q, mass_matrix).
active(composite) :- solver(Q, rnea_derivatives), wants_output(Q, mass_matrix).
