% solver_minv.lp -- the inverse joint-space inertia matrix M^-1(q) (minverse.lp).
active(position) :- solver(_, minv).
active(minverse) :- solver(_, minv).
output(minv) :- solver(_, minv), not explicit_outputs.
