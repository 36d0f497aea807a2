% solver_regressor.lp -- the joint-torque regressor Y(q, qd, qdd), tau = Y pi (regressor.lp).
active(position) :- solver(_, regressor).
active(velocity) :- solver(_, regressor).
active(acceleration) :- solver(_, regressor).
active(regressor) :- solver(_, regressor).
output(regressor) :- solver(_, regressor).
