% solver_fpk.lp -- forward position kinematics: poses of frames w.r.t. the root.
active(position) :- solver(_, fpk).
output(pose(F)) :- solver(_, fpk), not explicit_outputs, seg(F, _), not root(F).
