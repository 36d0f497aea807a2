% shape.lp -- the array an output's doubles form: the shape the Python API returns it in and the header
% documents. The C struct keeps every output flat, row-major.
%
%   scalar            one number (a Python float)
%   matrix(R, C)      R x C, row-major: element (i, j) is double i C + j
%   transform         a pose's 12 doubles, R (3 x 3, row-major) then p, as the 4 x 4 homogeneous matrix
%                     [R p; 0 0 0 1] (Pinocchio's SE3.homogeneous)
% An output without a shape is a vector of its size.

% shape(V, S): output V's doubles form S.
shape(V, scalar) :- output(V), var(V, Q, 1), scalar_quantity(Q).
shape(V, transform) :- output(V), var(V, pose, 12).
shape(V, matrix(N, N)) :- output(V), var(V, Q, _), square_quantity(Q), nv(N).
shape(V, matrix(6, N)) :- output(V), var(V, Q, _), frame_matrix_quantity(Q), nv(N).
shape(V, matrix(3, N)) :- output(V), var(V, com_jacobian, _), nv(N).
shape(V, matrix(N, S / N)) :- output(V), var(V, torque_regressor, S), nv(N).    % nv x 10 bodies

% The interface's copy of an output (interface.lp: a screw in Pinocchio's order, a constant copied) has
% the output's shape.
shape(iface(V), S) :- shape(V, S), converted(V).

% frame_matrix_quantity(Q): a 6 x nv matrix of a frame, rows [linear; angular], a column per qd entry.
frame_matrix_quantity(jacobian).
frame_matrix_quantity(jacobian_dot).
frame_matrix_quantity(frame_velocity_position_derivative).
frame_matrix_quantity(frame_velocity_velocity_derivative).
frame_matrix_quantity(frame_acceleration_position_derivative).
frame_matrix_quantity(frame_acceleration_velocity_derivative).
frame_matrix_quantity(frame_acceleration_acceleration_derivative).

% scalar_quantity(Q): a quantity that is one number.
scalar_quantity(mass).
scalar_quantity(solve_status).
% square_quantity(Q): an nv x nv matrix over the velocity DoFs (rows and columns in the order of qd).
square_quantity(joint_space_inertia).
square_quantity(inverse_inertia).
square_quantity(torque_position_derivative).
square_quantity(torque_velocity_derivative).
square_quantity(acceleration_position_derivative).
square_quantity(acceleration_velocity_derivative).
