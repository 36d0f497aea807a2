% solver_jacobian.lp -- frame Jacobians (jacobian.lp) of the frames the query names (default: leaves).
active(position) :- solver(_, jacobian).
active(jacobian) :- solver(_, jacobian).
