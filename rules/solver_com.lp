% solver_com.lp -- centre of mass, its Jacobian and the total mass (com.lp).
active(position) :- solver(_, com).
active(com) :- solver(_, com).
