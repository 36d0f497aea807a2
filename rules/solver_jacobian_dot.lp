% solver_jacobian_dot.lp -- dJ/dt of the frames the query names (jacobian_dot.lp; default: the leaves).
active(position) :- solver(_, jacobian_dot).
active(jacobian_dot) :- solver(_, jacobian_dot).
