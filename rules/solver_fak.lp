% solver_fak.lp -- forward acceleration kinematics: poses, twists and accelerations of every segment.
active(position) :- solver(_, fak).
active(velocity) :- solver(_, fak).
active(acceleration) :- solver(_, fak).
output(pose(R)) :- solver(_, fak), not explicit_outputs, segment_ref(R), not root(R).
output(twist(R)) :- solver(_, fak), not explicit_outputs, segment_ref(R), not root(R).
output(acc(R)) :- solver(_, fak), not explicit_outputs, segment_ref(R), not root(R).
