% solver_fpk.lp -- forward position kinematics: poses of frames w.r.t. the root (by default every named
% frame, demand.lp's default_frame).
active(position) :- solver(_, fpk).
output(pose(F)) :- solver(_, fpk), not explicit_outputs, default_frame(F), not root(F).
