% solver_frame_velocity_derivatives.lp -- d v(F) / dq and d v(F) / dqd of the frames the query names
% (frame_derivatives.lp; default: the leaves).
active(position) :- solver(_, frame_velocity_derivatives).
active(frame_derivatives) :- solver(_, frame_velocity_derivatives).
