% solver_coriolis.lp -- the Coriolis matrix C(q, qd) (coriolis.lp).
active(world) :- solver(_, coriolis).
active(coriolis) :- solver(_, coriolis).
active(support) :- solver(_, coriolis).
output("C") :- solver(_, coriolis).
