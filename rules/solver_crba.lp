% solver_crba.lp -- the joint-space inertia matrix M(q) (composite.lp).
active(position) :- solver(_, crba).
active(composite) :- solver(_, crba).
output(mass_matrix) :- solver(_, crba).
