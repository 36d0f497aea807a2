% operators.lp -- the catalogue of operators a closure may apply (each a dyn2b call or a short sequence).
%
% role(Op, Role, Mode): operator Op takes argument Role, read (in) or written (out); an accumulator
% both reads and writes (acc). Only the operator's name is used here; its variant parameters
% (joint kind, axis) are separate arguments.

role(joint_pose, offset, in).        role(joint_pose, q, in).         role(joint_pose, out, out).
role(pose_joint, parent, in).        role(pose_joint, offset, in).    role(pose_joint, q, in).
role(pose_joint, out, out).
role(pose_compose, a, in).           role(pose_compose, b, in).       role(pose_compose, out, out).
role(twist_outward, rel, in).        role(twist_outward, parent, in). role(twist_outward, qd, in).
role(twist_outward, out, out).
role(twist_to_frame, offset, in).    role(twist_to_frame, twist, in). role(twist_to_frame, out, out).
role(acc_outward, rel, in).          role(acc_outward, parent, in).   role(acc_outward, twist, in).
role(acc_outward, qd, in).           role(acc_outward, qdd, in).      role(acc_outward, out, out).
role(body_wrench, inertia, in).      role(body_wrench, twist, in).    role(body_wrench, acc, in).
role(body_wrench, out, out).
role(wrench_to_parent, rel, in).     role(wrench_to_parent, child, in). role(wrench_to_parent, parent, acc).
role(joint_torque, wrench, in).      role(joint_torque, out, out).
role(aba_init, inertia, in).         role(aba_init, twist, in).       role(aba_init, qd, in).
role(aba_init, ia, out).             role(aba_init, pa, out).         role(aba_init, bias, out).
role(aba_project, ia, in).           role(aba_project, pa, in).       role(aba_project, tau, in).
role(aba_project, u_vec, out).       role(aba_project, dinv, out).    role(aba_project, u, out).
role(aba_to_parent, rel, in).        role(aba_to_parent, ia, in).     role(aba_to_parent, pa, in).
role(aba_to_parent, bias, in).       role(aba_to_parent, u_vec, in).  role(aba_to_parent, dinv, in).
role(aba_to_parent, u, in).          role(aba_to_parent, parent_ia, acc). role(aba_to_parent, parent_pa, acc).
role(aba_accel, rel, in).            role(aba_accel, parent, in).     role(aba_accel, bias, in).
role(aba_accel, u_vec, in).          role(aba_accel, dinv, in).       role(aba_accel, u, in).
role(aba_accel, out, out).           role(aba_accel, qdd, out).

role(loop_error, wrt, in).           role(loop_error, of, in).        role(loop_error, out, out).
role(wrench_subtract, in, in).       role(wrench_subtract, out, acc).
role(copy_scalar, in, in).           role(copy_scalar, out, out).
role(add_scalar, in, in).            role(add_scalar, out, acc).
role(affine_scalar, in, in).       role(affine_scalar, scale, in). role(affine_scalar, offset, in).
role(affine_scalar, out, out).
role(scale_scalar, in, in).        role(scale_scalar, scale, in).  role(scale_scalar, out, out).
role(scale_add_scalar, in, in).      role(scale_add_scalar, scale, in). role(scale_add_scalar, out, acc).
role(joint_project, wrench, in).     role(joint_project, out, out).
role(driver_to_parent, rel, in).     role(driver_to_parent, wrench, in). role(driver_to_parent, sd, in).
role(driver_to_parent, u_vec, in).   role(driver_to_parent, dinv, in). role(driver_to_parent, out, out).
role(zero_system, lmat, out).        role(zero_system, evec, out).
role(constraint_energy, wrench, in). role(constraint_energy, sd, in).  role(constraint_energy, bias, in).
role(constraint_energy, u_vec, in).  role(constraint_energy, dinv, in). role(constraint_energy, ut, in).
role(constraint_energy, out, acc).
role(constraint_energy_root, wrench, in). role(constraint_energy_root, acc, in).
role(constraint_energy_root, out, acc).
role(constraint_coupling, sd1, in).  role(constraint_coupling, sd2, in). role(constraint_coupling, dinv, in).
role(constraint_coupling, out, acc). role(constraint_coupling, out_sym, acc).
role(constraint_solve, lmat, in).    role(constraint_solve, evec, in).  role(constraint_solve, rhs, in).
role(cut_direction, dir, in).        role(cut_direction, pose_seg, in). role(cut_direction, pose_of, in).
role(cut_direction, out, out).
role(cut_drift, dir, in).            role(cut_drift, pose_wrt, in).   role(cut_drift, pose_of, in).
role(cut_drift, twist_of, in).       role(cut_drift, twist_wrt, in).  role(cut_drift, out, out).
role(constraint_solve, out, out).

% An argument elem(V, I) is element I of array variable V: it reads or writes V.
arg_var(C, R, V) :- arg(C, R, V), not is_elem(V).
arg_var(C, R, V) :- arg(C, R, elem(V, _)).
is_elem(elem(V, I)) :- arg(_, _, elem(V, I)).

% operator(C, Op): closure C applies Op (from closure/2 below, whose operator term may carry variants).
% reads(C, V) / writes(C, V): data flow of closure C, from its arguments' roles.
closure_op(C, Op) :- closure(C, Op).
reads(C, V)  :- closure_op(C, Op), arg_var(C, R, V), role(Op, R, in).
reads(C, V)  :- closure_op(C, Op), arg_var(C, R, V), role(Op, R, acc).
writes(C, V) :- closure_op(C, Op), arg_var(C, R, V), role(Op, R, out).
writes(C, V) :- closure_op(C, Op), arg_var(C, R, V), role(Op, R, acc).
