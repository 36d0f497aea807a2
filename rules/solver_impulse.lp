% solver_impulse.lp -- impulse dynamics on the query's contacts (impulse.lp): dq_after and impulse_c.
active(position) :- solver(_, impulse).
active(impulse) :- solver(_, impulse).
output("dq_after") :- solver(_, impulse).
output("impulse_c") :- contact_rows(_).
