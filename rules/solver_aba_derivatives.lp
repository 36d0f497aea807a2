% solver_aba_derivatives.lp -- forward dynamics and its partial derivatives: qdd (ABA), then
% dqdd/dq = -M^-1 dtau/dq and dqdd/dqd = -M^-1 dtau/dqd at that qdd (derivatives.lp, minverse.lp),
% and dqdd/dtau = M^-1.
active(position) :- solver(_, aba_derivatives).
active(velocity) :- solver(_, aba_derivatives).
active(articulated) :- solver(_, aba_derivatives).
active(derivatives) :- solver(_, aba_derivatives).
active(minverse) :- solver(_, aba_derivatives).
output(qdd(J)) :- solver(_, aba_derivatives), not explicit_outputs, tree_joint(J).
output(dqdd_dq) :- solver(_, aba_derivatives), not explicit_outputs.
output(dqdd_dqd) :- solver(_, aba_derivatives), not explicit_outputs.
output(minv) :- solver(_, aba_derivatives), not explicit_outputs.
named_output(aba_derivatives, qdd).  named_output(aba_derivatives, dqdd_dq).
named_output(aba_derivatives, dqdd_dqd).  named_output(aba_derivatives, minv).
output(qdd(J)) :- solver(Q, aba_derivatives), wants_output(Q, qdd), tree_joint(J).
output(dqdd_dq) :- solver(Q, aba_derivatives), wants_output(Q, dqdd_dq).
output(dqdd_dqd) :- solver(Q, aba_derivatives), wants_output(Q, dqdd_dqd).
output(minv) :- solver(Q, aba_derivatives), wants_output(Q, minv).
