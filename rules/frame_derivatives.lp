% frame_derivatives.lp -- the partial derivatives of frames' spatial velocities and accelerations
% (Pinocchio's getFrameVelocityDerivatives, getFrameAccelerationDerivatives after
% computeForwardKinematicsDerivatives): 6 x nv matrices, row-major, rows [linear (3); angular (3)],
% a column per DoF (Pinocchio's tangent convention for joints of several DoF), in reference world
% (root axes, root origin) or local (F's axes and origin), from the root motion of root_motion.lp:
%
%   fd_support(F, A): the joint moving A supports frame F
%   column of DoF c of A, [ov, oa] = root_twist, root_acc of: P A's parent segment, R F's segment:
%     world:  dv_dq = c xm (ov(R) - ov(P))                                      dv_dv = c
%             da_dq = c xm (oa(R) - oa(P)) - (c xm ov(P)) xm (ov(R) - ov(P))      da_da = c
%             da_dv = (ov(A) - ov(R) + ov(P)) xm c
%     local:  Ad(pose(F))^-1 of   dv_dq = ov(P) xm c,  dv_dv = c,  da_dv and da_da as world's,
%                                 da_dq = oa(P) xm c + (ov(P) xm c) xm (ov(R) - ov(P))
% (q moves A's subtree about c; local also turns Ad(pose(F))^-1 by it). The accelerations are
% Pinocchio's data.a, without gravity (zero at the root). The other columns are zero.
% frame_velocity_derivatives gives dv_dq and dv_dv, frame_acceleration_derivatives dv_dq, da_dq,
% da_dv and da_da (Pinocchio's v_partial_dq, a_partial_dq, a_partial_dv, a_partial_da).

active(root_motion) :- active(frame_derivatives).

% fd_frame(F): the query asks for F's derivatives (kl:jacobian-of; by default every leaf frame).
fd_frame(F) :- wants(_, jacobian, F), seg(F, _), active(frame_derivatives), nv(N), N > 0.
fd_frame(F) :- active(frame_derivatives), not explicit_outputs, leaf(F), seg(F, _), nv(N), N > 0.

% the reference frame, world unless the query names one; local_world_aligned is not derived here
fd_reference(K) :- jacobian_reference(_, K), active(frame_derivatives).
has_fd_reference :- jacobian_reference(_, _), active(frame_derivatives).
fd_reference(world) :- active(frame_derivatives), not has_fd_reference.
error(frame_derivative_reference, Q, K) :- jacobian_reference(Q, K), active(frame_derivatives), K != world,
                                            K != local.

% fd_kind(K): the solver's kind of derivatives: velocity or acceleration
fd_kind(velocity) :- solver(_, frame_velocity_derivatives).
fd_kind(acceleration) :- solver(_, frame_acceleration_derivatives).

var(dv_dq(F), frame_velocity_position_derivative, 6 * N) :- fd_frame(F), nv(N).
var(dv_dv(F), frame_velocity_velocity_derivative, 6 * N) :- fd_frame(F), nv(N), fd_kind(velocity).
var(da_dq(F), frame_acceleration_position_derivative, 6 * N) :- fd_frame(F), nv(N), fd_kind(acceleration).
var(da_dv(F), frame_acceleration_velocity_derivative, 6 * N) :- fd_frame(F), nv(N), fd_kind(acceleration).
var(da_da(F), frame_acceleration_acceleration_derivative, 6 * N) :- fd_frame(F), nv(N), fd_kind(acceleration).
output(dv_dq(F)) :- fd_frame(F).
output(dv_dv(F)) :- fd_frame(F), fd_kind(velocity).
output(da_dq(F)) :- fd_frame(F), fd_kind(acceleration).
output(da_dv(F)) :- fd_frame(F), fd_kind(acceleration).
output(da_da(F)) :- fd_frame(F), fd_kind(acceleration).

fd_support(F, R) :- fd_frame(F), seg(F, R), seg_parent(R, _).
fd_support(F, Ap) :- fd_support(F, A), seg_parent(A, Ap), seg_parent(Ap, _).

% Every matrix is cleared once, then its supporting columns are written.
fd_matrix(F, dv_dq(F)) :- fd_frame(F).
fd_matrix(F, dv_dv(F)) :- fd_frame(F), fd_kind(velocity).
fd_matrix(F, da_dq(F)) :- fd_frame(F), fd_kind(acceleration).
fd_matrix(F, da_dv(F)) :- fd_frame(F), fd_kind(acceleration).
fd_matrix(F, da_da(F)) :- fd_frame(F), fd_kind(acceleration).
closure(fd_zero(V), zero_array) :- fd_matrix(_, V).
arg(fd_zero(V), out, V) :- closure(fd_zero(V), _).
variant(fd_zero(V), n, 6 * N) :- closure(fd_zero(V), _), nv(N).

fd_operator(velocity, frame_velocity_derivative).
fd_operator(acceleration, frame_acceleration_derivative).
closure(fd_entry(F, A), Op) :- fd_support(F, A), fd_kind(K), fd_operator(K, Op).
arg(fd_entry(F, A), col, col(A)) :- closure(fd_entry(F, A), _).
arg(fd_entry(F, A), parent_twist, root_twist(P)) :- closure(fd_entry(F, A), _), seg_parent(A, P).
arg(fd_entry(F, A), frame_twist, root_twist(R)) :- closure(fd_entry(F, A), frame_acceleration_derivative),
                                                  seg(F, R).
arg(fd_entry(F, A), frame_twist, root_twist(R)) :- closure(fd_entry(F, A), frame_velocity_derivative),
                                                  seg(F, R), fd_reference(world).
arg(fd_entry(F, A), twist, root_twist(A)) :- closure(fd_entry(F, A), frame_acceleration_derivative).
arg(fd_entry(F, A), parent_acc, root_acc(P)) :- closure(fd_entry(F, A), frame_acceleration_derivative),
                                               seg_parent(A, P).
arg(fd_entry(F, A), frame_acc, root_acc(R)) :- closure(fd_entry(F, A), frame_acceleration_derivative),
                                              seg(F, R).
arg(fd_entry(F, A), pose, pose(F)) :- closure(fd_entry(F, A), _), fd_reference(local).
arg(fd_entry(F, A), dv_dq, elem(dv_dq(F), col(J))) :- closure(fd_entry(F, A), _), seg_joint(A, J, _, _).
arg(fd_entry(F, A), dv_dv, elem(dv_dv(F), col(J))) :- closure(fd_entry(F, A), frame_velocity_derivative),
                                                     seg_joint(A, J, _, _).
arg(fd_entry(F, A), da_dq, elem(da_dq(F), col(J))) :- closure(fd_entry(F, A), frame_acceleration_derivative),
                                                     seg_joint(A, J, _, _).
arg(fd_entry(F, A), da_dv, elem(da_dv(F), col(J))) :- closure(fd_entry(F, A), frame_acceleration_derivative),
                                                     seg_joint(A, J, _, _).
arg(fd_entry(F, A), da_da, elem(da_da(F), col(J))) :- closure(fd_entry(F, A), frame_acceleration_derivative),
                                                     seg_joint(A, J, _, _).
variant(fd_entry(F, A), reference, K) :- closure(fd_entry(F, A), _), fd_reference(K).
variant(fd_entry(F, A), stride, N) :- closure(fd_entry(F, A), _), nv(N).
variant(fd_entry(F, A), n, D) :- closure(fd_entry(F, A), _), seg_nv(A, D).

site(fd_zero(V), R, outward, 0) :- closure(fd_zero(V), _), root(R), segment_ref(R).
site(fd_entry(F, A), R, outward, 12) :- closure(fd_entry(F, A), _), seg(F, R).

role(frame_velocity_derivative, col, in).          role(frame_velocity_derivative, parent_twist, in).
role(frame_velocity_derivative, frame_twist, in).  role(frame_velocity_derivative, pose, in).
role(frame_velocity_derivative, dv_dq, out).       role(frame_velocity_derivative, dv_dv, out).
role(frame_acceleration_derivative, col, in).      role(frame_acceleration_derivative, parent_twist, in).
role(frame_acceleration_derivative, parent_acc, in). role(frame_acceleration_derivative, twist, in).
role(frame_acceleration_derivative, frame_twist, in). role(frame_acceleration_derivative, frame_acc, in).
role(frame_acceleration_derivative, pose, in).     role(frame_acceleration_derivative, dv_dq, out).
role(frame_acceleration_derivative, da_dq, out).   role(frame_acceleration_derivative, da_dv, out).
role(frame_acceleration_derivative, da_da, out).
