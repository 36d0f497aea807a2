% policy_frame.lp -- frame: body | root, the frame twists, accelerations and forces are accumulated in.
%
%   body (default): every screw in its segment's own frame (velocity.lp, acceleration.lp, force.lp,
%         articulated.lp): frame changes X between parent and child, the joint's fixed S.
%   root: every screw in the stationary root frame (Pinocchio's WORLD: root axes, the root's origin);
%         the parent-child frame changes vanish and the joint's column col(R) = Ad(pose(R)) S
%         (columns.lp) moves instead; the inertias are brought to the root once per segment:
%     twist:   v(R) = v(Rp) + col(R) qd
%     acc:     a(R) = a(Rp) + col(R) qdd + v(R) xm (col(R) qd)          a(root) = the base acceleration
%     RNEA:    I0(R) = X*(pose(R)) I(R) X(pose(R))^-1;  f(R) = I0 a + v xf I0 v;  f(Rp) += f(R);
%              tau = col(R) . f(R)
%     ABA:     IA(R) = I0(R);  pA = v xf I0 v;  c = v xm (col qd);  U = IA col;  D = col . U;
%              u = tau - col . pA;  IA(Rp) += IA - U U^T / D;  pA(Rp) += pA + Ia c + U u / D;
%              a'(R) = a(Rp) + c;  qdd = (u - U . a') / D;  a(R) = a' + col qdd
%   Another frame F of a segment R has R's twist (a WORLD twist is the same for every point of a body).
% The two give the same torques and accelerations; they differ in cost (dyn2b/rootframe.h) and in the
% frame of the twist and acceleration outputs (the header says which).

policy_default(frame, body).
policy_value(frame, body).
policy_value(frame, root).

frame_root :- policy(frame, root).
active(columns) :- frame_root, active(velocity).

% The quantities of the root-frame screws (their units in the header), instead of the segments' own.
var(twist(R), twist_root, 6) :- segment_ref(R), frame_root.
var(twist_frame(F), twist_root, 6) :- seg(F, R), F != R, frame_root.
var(acc(R), acceleration_root, 6) :- segment_ref(R), frame_root.
var(wrench(R), wrench_root, 6) :- segment_ref(R), frame_root.
var(inertia_root(R), rigid_body_inertia_root, 13) :- seg_parent(R, _), frame_root.

% v(R) = v(Rp) + col(R) qd
closure(twist_root(R), twist_root) :- seg_parent(R, _), active(velocity), frame_root.
arg(twist_root(R), parent, twist(Rp)) :- closure(twist_root(R), _), seg_parent(R, Rp).
arg(twist_root(R), col, col(R)) :- closure(twist_root(R), _).
arg(twist_root(R), qd, qd(J)) :- closure(twist_root(R), _), seg_joint(R, J, _, _).
arg(twist_root(R), out, twist(R)) :- closure(twist_root(R), _).

% another frame F of R: v(F) = v(R)
closure(twist_frame_root(F), screw_copy) :- seg(F, R), F != R, active(velocity), frame_root.
arg(twist_frame_root(F), in, twist(R)) :- closure(twist_frame_root(F), _), seg(F, R).
arg(twist_frame_root(F), out, twist_frame(F)) :- closure(twist_frame_root(F), _).

% a(R) = a(Rp) + col(R) qdd + v(R) xm (col(R) qd)
closure(acc_root(R), acc_root) :- seg_parent(R, _), active(acceleration), frame_root.
arg(acc_root(R), parent, acc(Rp)) :- closure(acc_root(R), _), seg_parent(R, Rp).
arg(acc_root(R), twist, twist(R)) :- closure(acc_root(R), _).
arg(acc_root(R), col, col(R)) :- closure(acc_root(R), _).
arg(acc_root(R), qd, qd(J)) :- closure(acc_root(R), _), seg_joint(R, J, _, _).
arg(acc_root(R), qdd, qdd(J)) :- closure(acc_root(R), _), seg_joint(R, J, _, _).
arg(acc_root(R), out, acc(R)) :- closure(acc_root(R), _).

% I0(R) = X*(pose(R)) I(R) X(pose(R))^-1
root_inertia_needed :- active(force), frame_root.
root_inertia_needed :- active(articulated), frame_root.
closure(inertia_root(R), inertia_to_root) :- seg_parent(R, _), root_inertia_needed.
arg(inertia_root(R), pose, pose(R)) :- closure(inertia_root(R), _).
arg(inertia_root(R), inertia, inertia(R)) :- closure(inertia_root(R), _).
arg(inertia_root(R), out, inertia_root(R)) :- closure(inertia_root(R), _).

% f(R) = I0 a + v xf I0 v  (force.lp's operator, with the root inertia)
closure(body_wrench_root(R), body_wrench) :- seg_parent(R, _), active(force), frame_root.
arg(body_wrench_root(R), inertia, inertia_root(R)) :- closure(body_wrench_root(R), _).
arg(body_wrench_root(R), twist, twist(R)) :- closure(body_wrench_root(R), _).
arg(body_wrench_root(R), acc, acc(R)) :- closure(body_wrench_root(R), _).
arg(body_wrench_root(R), out, wrench(R)) :- closure(body_wrench_root(R), _).

% f(Rp) += f(R)
closure(wrench_up_root(R), wrench_add) :- seg_parent(R, Rp), seg_parent(Rp, _), active(force), frame_root.
arg(wrench_up_root(R), child, wrench(R)) :- closure(wrench_up_root(R), _).
arg(wrench_up_root(R), parent, wrench(Rp)) :- closure(wrench_up_root(R), _), seg_parent(R, Rp).

% tau = col(R) . f(R)
closure(torque_root(J), joint_torque_root) :- seg_joint(_, J, _, _), active(force), frame_root.
arg(torque_root(J), col, col(R)) :- closure(torque_root(J), _), seg_joint(R, J, _, _).
arg(torque_root(J), wrench, wrench(R)) :- closure(torque_root(J), _), seg_joint(R, J, _, _).
arg(torque_root(J), out, tau(J)) :- closure(torque_root(J), _).

% ABA: IA(R) = I0(R);  pA = v xf I0 v;  c = v xm (col qd)
closure(aba_init_root(R), aba_init_root) :- seg_parent(R, _), active(articulated), frame_root.
arg(aba_init_root(R), inertia, inertia_root(R)) :- closure(aba_init_root(R), _).
arg(aba_init_root(R), twist, twist(R)) :- closure(aba_init_root(R), _).
arg(aba_init_root(R), col, col(R)) :- closure(aba_init_root(R), _).
arg(aba_init_root(R), qd, qd(J)) :- closure(aba_init_root(R), _), seg_joint(R, J, _, _).
arg(aba_init_root(R), ia, ia(R)) :- closure(aba_init_root(R), _).
arg(aba_init_root(R), pa, pa(R)) :- closure(aba_init_root(R), _).
arg(aba_init_root(R), bias, bias_acc(R)) :- closure(aba_init_root(R), _).

% U = IA col;  1/D;  u = tau - col . pA
closure(aba_project_root(R), aba_project_root) :- seg_parent(R, _), active(articulated), frame_root.
arg(aba_project_root(R), ia, ia(R)) :- closure(aba_project_root(R), _).
arg(aba_project_root(R), pa, pa(R)) :- closure(aba_project_root(R), _).
arg(aba_project_root(R), col, col(R)) :- closure(aba_project_root(R), _).
arg(aba_project_root(R), tau, tau(J)) :- closure(aba_project_root(R), _), seg_joint(R, J, _, _).
arg(aba_project_root(R), u_vec, u_vec(R)) :- closure(aba_project_root(R), _).
arg(aba_project_root(R), dinv, dinv(R)) :- closure(aba_project_root(R), _).
arg(aba_project_root(R), u, u(R)) :- closure(aba_project_root(R), _).

% IA(Rp) += IA - U U^T / D;  pA(Rp) += pA + Ia c + U u / D
closure(aba_to_parent_root(R), aba_to_parent_root) :- seg_parent(R, Rp), seg_parent(Rp, _), active(articulated),
                                                      frame_root.
arg(aba_to_parent_root(R), ia, ia(R)) :- closure(aba_to_parent_root(R), _).
arg(aba_to_parent_root(R), pa, pa(R)) :- closure(aba_to_parent_root(R), _).
arg(aba_to_parent_root(R), bias, bias_acc(R)) :- closure(aba_to_parent_root(R), _).
arg(aba_to_parent_root(R), u_vec, u_vec(R)) :- closure(aba_to_parent_root(R), _).
arg(aba_to_parent_root(R), dinv, dinv(R)) :- closure(aba_to_parent_root(R), _).
arg(aba_to_parent_root(R), u, u(R)) :- closure(aba_to_parent_root(R), _).
arg(aba_to_parent_root(R), parent_ia, ia(Rp)) :- closure(aba_to_parent_root(R), _), seg_parent(R, Rp).
arg(aba_to_parent_root(R), parent_pa, pa(Rp)) :- closure(aba_to_parent_root(R), _), seg_parent(R, Rp).

% a'(R) = a(Rp) + c;  qdd = (u - U . a') / D;  a(R) = a' + col qdd
closure(aba_accel_root(R), aba_accel_root) :- seg_parent(R, _), active(articulated), frame_root.
arg(aba_accel_root(R), parent, acc(Rp)) :- closure(aba_accel_root(R), _), seg_parent(R, Rp).
arg(aba_accel_root(R), bias, bias_acc(R)) :- closure(aba_accel_root(R), _).
arg(aba_accel_root(R), u_vec, u_vec(R)) :- closure(aba_accel_root(R), _).
arg(aba_accel_root(R), dinv, dinv(R)) :- closure(aba_accel_root(R), _).
arg(aba_accel_root(R), u, u(R)) :- closure(aba_accel_root(R), _).
arg(aba_accel_root(R), col, col(R)) :- closure(aba_accel_root(R), _).
arg(aba_accel_root(R), out, acc(R)) :- closure(aba_accel_root(R), _).
arg(aba_accel_root(R), qdd, qdd(J)) :- closure(aba_accel_root(R), _), seg_joint(R, J, _, _).

% Places: after the segment's pose and column (columns.lp: rank 7), the body-frame steps' order.
site(twist_root(R), R, outward, 8) :- closure(twist_root(R), _).
site(twist_frame_root(F), R, outward, 9) :- closure(twist_frame_root(F), _), seg(F, R).
site(acc_root(R), R, outward, 10) :- closure(acc_root(R), _).
site(inertia_root(R), R, outward, 11) :- closure(inertia_root(R), _).
site(body_wrench_root(R), R, outward, 12) :- closure(body_wrench_root(R), _).
site(aba_init_root(R), R, outward, 12) :- closure(aba_init_root(R), _).
site(torque_root(J), R, inward, 1) :- closure(torque_root(J), _), seg_joint(R, J, _, _).
site(wrench_up_root(R), R, inward, 2) :- closure(wrench_up_root(R), _).
site(aba_project_root(R), R, inward, 1) :- closure(aba_project_root(R), _).
site(aba_to_parent_root(R), R, inward, 2) :- closure(aba_to_parent_root(R), _).
site(aba_accel_root(R), R, final, 5) :- closure(aba_accel_root(R), _).

% What the root frame does not cover yet: a clear error naming the policy's query.
frame_root_solver(fvk). frame_root_solver(fak). frame_root_solver(rnea). frame_root_solver(aba).
frame_root_solver(nle).
error(frame_root_unsupported, Q, S) :- frame_root, solver(Q, S), not frame_root_solver(S).
error(frame_root_unsupported, J, free_flyer) :- frame_root, tree_joint(J), joint_kind(J, free).
error(frame_root_unsupported, K, driver) :- frame_root, driver(_, K, _, _).
error(frame_root_unsupported, Q, articulated_inertia_cached) :- frame_root, aba_split, solver(Q, _).
