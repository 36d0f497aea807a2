% solver_fvk.lp -- forward velocity kinematics: poses and twists of every segment.
active(position) :- solver(_, fvk).
active(velocity) :- solver(_, fvk).
output(pose(R)) :- solver(_, fvk), not explicit_outputs, segment_ref(R), not root(R).
output(twist(R)) :- solver(_, fvk), not explicit_outputs, segment_ref(R), not root(R).
