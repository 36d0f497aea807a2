% solver_hd.lp -- hybrid dynamics (Vereshchagin): ABA with external wrenches, feed-forward torques and
% Cartesian acceleration constraints; outputs joint accelerations and constraint force magnitudes.
active(position) :- solver(_, hd).
active(velocity) :- solver(_, hd).
active(articulated) :- solver(_, hd).
active(drivers) :- solver(_, hd).
output(qdd(J)) :- solver(_, hd), not explicit_outputs, tree_joint(J).
