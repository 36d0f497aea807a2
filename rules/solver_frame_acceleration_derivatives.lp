% solver_frame_acceleration_derivatives.lp -- d v(F) / dq and d a(F) / dq, dqd, dqdd of the frames the
% query names (frame_derivatives.lp; default: the leaves).
active(position) :- solver(_, frame_acceleration_derivatives).
active(frame_derivatives) :- solver(_, frame_acceleration_derivatives).
