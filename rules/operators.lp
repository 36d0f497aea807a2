% operators.lp -- the catalogue of operators a closure may apply (each a dyn2b call or a short sequence).
%
% role(Op, Role, Mode): operator Op takes argument Role, read (in) or written (out); an accumulator
% both reads and writes (acc). Only the operator's name is used here; its variant parameters
% (joint kind, axis) are separate arguments.
% Every operator's roles are declared here, the operators of each rule file's closures together (an
% extension's own operators in its rules, extensions/rules/).
%
% The vocabulary every synthesis step's rule file writes (docs/ir.md: how each reaches the IR):
%   closure(C, Op):        C is a step applying operator Op.
%   arg(C, Role, V):       closure C binds its role Role (declared below) to variable V (or elem(V, I)).
%   variant(C, Key, X):    closure C is specialised on X for Key (kind, axis, sign, n, offset, ...).
%   var(V, Quantity, Size): V is a datum of Size doubles meaning Quantity.
%   constant(V, K):        V's value is known at synthesis, folded by rule K (codegen/ir.py).
%   site(C, R, Sweep, Rank): C runs for segment R in sweep Sweep (schedule.lp), Rank-th there.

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

% the operators of centroidal.lp
role(momentum_acc, cols, in).        role(momentum_acc, qd, in).      role(momentum_acc, out, acc).
role(momentum_rate_acc, cols, in).   role(momentum_rate_acc, dcols, in). role(momentum_rate_acc, qd, in).
role(momentum_rate_acc, qdd, in).    role(momentum_rate_acc, out, acc).
role(inertia_through_joint, child, in). role(inertia_through_joint, parent, acc).
role(inertia_through_joint, q, in).  role(inertia_through_joint, offset, in).
role(momentum_cols_local, pose, in). role(momentum_cols_local, inertia, in). role(momentum_cols_local, out, out).
role(inertia_com, inertia, in).      role(inertia_com, com, out).     role(inertia_com, mass, out).
role(centroidal_momentum, momentum, in). role(centroidal_momentum, com, in). role(centroidal_momentum, out, out).
role(centroidal_cols, cols, in).     role(centroidal_cols, com, in).  role(centroidal_cols, out, out).
role(centroidal_dcols, dcols, in).   role(centroidal_dcols, cols, in). role(centroidal_dcols, com, in).
role(centroidal_dcols, momentum, in). role(centroidal_dcols, mass, in). role(centroidal_dcols, out, out).
% the operators of classical_acceleration.lp
role(classical_acceleration, twist, in).  role(classical_acceleration, acc, in).
role(classical_acceleration, offset, in). role(classical_acceleration, pose, in).
role(classical_acceleration, out, out).
% the operators of columns.lp
role(joint_column, pose, in).        role(joint_column, out, out).
% the operators of com.lp
role(com_segment, pose, in).         role(com_segment, inertia, in).  role(com_segment, out, out).
role(com_to_parent, child, in).      role(com_to_parent, parent, acc).
role(com_total, sum, in).            role(com_total, com, out).       role(com_total, mass, out).
role(com_column, col, in).           role(com_column, sum, in).       role(com_column, mass, in).
role(com_column, out, out).
% the operators of composite.lp
role(zero_array, out, out).
role(inertia_copy, in, in).          role(inertia_copy, out, out).
role(inertia_to_parent, rel, in).    role(inertia_to_parent, child, in). role(inertia_to_parent, parent, acc).
role(inertia_column, inertia, in).   role(inertia_column, out, out).
role(wrench_move, rel, in).          role(wrench_move, in, in).       role(wrench_move, out, out).
role(mass_entry, force, in).         role(mass_entry, out, out).      role(mass_entry, out_sym, out).
% the operators of coriolis.lp
role(coriolis_cols, inertia, in).    role(coriolis_cols, variation, in). role(coriolis_cols, col, in).
role(coriolis_cols, dcol, in).       role(coriolis_cols, out, out).   role(coriolis_cols, out_t, out).
role(coriolis_entries_up, col, in).  role(coriolis_entries_up, force, in). role(coriolis_entries_up, out, out).
role(coriolis_entries_down, cols, in). role(coriolis_entries_down, tcols, in).
role(coriolis_entries_down, col, in). role(coriolis_entries_down, dcol, in). role(coriolis_entries_down, out, out).
% the operators of derivatives.lp
role(zero_matrix, out, out).
% the operators of derivatives_world.lp
role(world_body, pose, in).       role(world_body, inertia, in).   role(world_body, twist, in).
role(world_body, acc, in).        role(world_body, ov, out).       role(world_body, oa, out).
role(world_body, yc, out).        role(world_body, bc, out).       role(world_body, wrench, out).
role(world_seed, col, in).        role(world_seed, parent_ov, in). role(world_seed, parent_oa, in).
role(world_seed, ov, in).         role(world_seed, dv, out).       role(world_seed, da, out).
role(world_seed, dav, out).
role(world_force, col, in).       role(world_force, yc, in).       role(world_force, bc, in).
role(world_force, wrench, in).    role(world_force, dv, in).       role(world_force, da, in).
role(world_force, dav, in).       role(world_force, dfq, out).     role(world_force, dfv, out).
role(world_force, fa, out).       role(world_force, bj, out).
role(world_entry_up, col, in).    role(world_entry_up, dfq, in).   role(world_entry_up, dfv, in).
role(world_entry_up, out, out).   role(world_entry_up, out_v, out). role(world_entry_up, wrench, in).
role(world_entry_down, fa, in).   role(world_entry_down, bj, in).  role(world_entry_down, col, in).
role(world_entry_down, dv, in).   role(world_entry_down, da, in).  role(world_entry_down, dav, in).
role(world_entry_down, out, out). role(world_entry_down, out_v, out).
role(world_composite_up, yc, in). role(world_composite_up, bc, in).
role(world_composite_up, parent_yc, acc). role(world_composite_up, parent_bc, acc).
role(world_composite_up, wrench, in). role(world_composite_up, parent_wrench, acc).
% the operators of drivers.lp
role(constraint_rhs, in, in).    role(constraint_rhs, dir, in).    role(constraint_rhs, pose, in).
role(constraint_rhs, acc, in).   role(constraint_rhs, local, in).  role(constraint_rhs, twist, in).
role(constraint_rhs, out, out).
% the operators of energy.lp
role(kinetic_energy, inertia, in).   role(kinetic_energy, twist, in).  role(kinetic_energy, out, acc).
role(potential_energy, pose, in).    role(potential_energy, inertia, in). role(potential_energy, gravity, in).
role(potential_energy, out, acc).
role(energy_sum, kinetic, in).       role(energy_sum, potential, in). role(energy_sum, out, out).
% the operators of external.lp
role(wrench_from_interface, in, in).  role(wrench_from_interface, offset, in).
role(wrench_from_interface, out, out).
% the operators of frame_derivatives.lp
role(frame_velocity_derivative, col, in).          role(frame_velocity_derivative, parent_twist, in).
role(frame_velocity_derivative, frame_twist, in).  role(frame_velocity_derivative, pose, in).
role(frame_velocity_derivative, dv_dq, out).       role(frame_velocity_derivative, dv_dv, out).
role(frame_acceleration_derivative, col, in).      role(frame_acceleration_derivative, parent_twist, in).
role(frame_acceleration_derivative, parent_acc, in). role(frame_acceleration_derivative, twist, in).
role(frame_acceleration_derivative, frame_twist, in). role(frame_acceleration_derivative, frame_acc, in).
role(frame_acceleration_derivative, pose, in).     role(frame_acceleration_derivative, dv_dq, out).
role(frame_acceleration_derivative, da_dq, out).   role(frame_acceleration_derivative, da_dv, out).
role(frame_acceleration_derivative, da_da, out).
% the operators of grasp_blocks.lp
role(grasp_cut_directions, dir, in). role(grasp_cut_directions, pose_seg, in).
role(grasp_cut_directions, pose_of, in). role(grasp_cut_directions, out, out).
role(grasp_drift, dir, in). role(grasp_drift, pose_wrt, in). role(grasp_drift, pose_of, in).
role(grasp_drift, twist_of, in).
role(grasp_drift, twist_wrt, in). role(grasp_drift, rhs, out).
role(block_project, dir, in). role(block_project, out, out).
role(block_to_parent, rel, in). role(block_to_parent, dir, in). role(block_to_parent, sd, in).
role(block_to_parent, u_vec, in). role(block_to_parent, dinv, in). role(block_to_parent, out, out).
role(block_energy, dir, in). role(block_energy, sd, in). role(block_energy, bias, in).
role(block_energy, u_vec, in). role(block_energy, dinv, in). role(block_energy, ut, in).
role(block_energy, evec, acc).
role(block_energy_root, dir, in). role(block_energy_root, acc, in). role(block_energy_root, evec, acc).
role(block_coupling, sd1, in). role(block_coupling, sd2, in). role(block_coupling, dinv, in).
role(block_coupling, lmat, acc).
role(block_u, sd, in). role(block_u, nu, in). role(block_u, out, acc).
% the operators of grasp_inverse.lp
role(grasp_gather, in, in).       role(grasp_gather, out, out).
role(grasp_distribute, map, in).  role(grasp_distribute, internal, in).
role(grasp_distribute, wrench, acc). role(grasp_distribute, out, out).
role(grasp_scatter, in, in).      role(grasp_scatter, out, out).
role(grasp_reaction, pose_seg, in). role(grasp_reaction, pose_of, in).
role(grasp_reaction, wrench, in). role(grasp_reaction, out, acc).
% the operators of grasps.lp
role(grasp_wrench, tx, in). role(grasp_wrench, ty, in). role(grasp_wrench, tz, in).
role(grasp_wrench, fx, in). role(grasp_wrench, fy, in). role(grasp_wrench, fz, in).
role(grasp_wrench, out, out).
% the operators of impulse.lp
role(ltl_factor, tree, in).          role(ltl_factor, in, in).        role(ltl_factor, out, out).
role(contact_rows, tree, in).        role(contact_velocity, tree, in). role(contact_block, tree, in).
role(contact_back, tree, in).        role(contact_after, tree, in).
role(contact_rows, factor, in).      role(contact_rows, jacobian, in). role(contact_rows, out, out).
role(contact_velocity, jacobian, in). role(contact_velocity, qd, in). role(contact_velocity, r, in).
role(contact_velocity, out, out).
role(contact_block, rows_of, in).    role(contact_block, cols_of, in). role(contact_block, out, out).
role(contact_block, out_sym, out).
role(spd_solve, in, in).             role(spd_solve, rhs, in).        role(spd_solve, out, out).
role(contact_back, rows_of, in).     role(contact_back, impulse, in). role(contact_back, out, acc).
role(contact_after, factor, in).     role(contact_after, impulse, in). role(contact_after, qd, in).
role(contact_after, r, in).
role(contact_after, out, out).
% the operators of interface.lp
role(screw_swap, in, in).  role(screw_swap, out, out).  role(copy_array, in, in).  role(copy_array, out, out).
% the operators of jacobian.lp
role(jacobian_column, col, in).      role(jacobian_column, pose, in). role(jacobian_column, out, out).
% the operators of jacobian_dot.lp
role(jacobian_dot_column, col, in).  role(jacobian_dot_column, rate, in).
role(jacobian_dot_column, twist, in). role(jacobian_dot_column, frame_twist, in).
role(jacobian_dot_column, pose, in). role(jacobian_dot_column, out, out).
% the operators of mimic.lp
role(column_scale_add, in, in).      role(column_scale_add, scale, in). role(column_scale_add, out, acc).
% the operators of minverse.lp
role(spd_inverse, in, in).           role(spd_inverse, work, out).    role(spd_inverse, out, out).
role(minv_init, inertia, in).        role(minv_init, ia, out).
role(minv_project, ia, in).          role(minv_project, subspace, in). role(minv_project, u_vec, out).
role(minv_project, dinv, out).
role(minv_u, subspace, in).          role(minv_u, dinv, in).          role(minv_u, force, in).
role(minv_u, out, out).
role(minv_reduce, rel, in).          role(minv_reduce, ia, in).       role(minv_reduce, u_vec, in).
role(minv_reduce, dinv, in).         role(minv_reduce, parent_ia, acc).
role(minv_up, rel, in).              role(minv_up, force, in).        role(minv_up, u_vec, in).
role(minv_up, mu, in).               role(minv_up, out, out).
role(minv_up_unit, rel, in).         role(minv_up_unit, u_vec, in).   role(minv_up_unit, mu, in).
role(minv_up_unit, out, out).
role(minv_row_top, subspace, in).    role(minv_row_top, mu, in).      role(minv_row_top, acc, out).
role(minv_row_top, out, out).
role(minv_row, rel, in).             role(minv_row, parent, in).      role(minv_row, subspace, in).
role(minv_row, u_vec, in).           role(minv_row, dinv, in).        role(minv_row, mu, in).
role(minv_row, acc, out).            role(minv_row, out, out).
role(minv_row_cross, rel, in).       role(minv_row_cross, parent, in). role(minv_row_cross, subspace, in).
role(minv_row_cross, u_vec, in).     role(minv_row_cross, dinv, in).  role(minv_row_cross, acc, out).
role(minv_row_cross, out, out).
role(mat_neg_mul, a, in).            role(mat_neg_mul, b, in).        role(mat_neg_mul, out, out).
% the operators of policy_articulated_inertia.lp
role(aba_init_ia, inertia, in).      role(aba_init_ia, ia, out).
role(aba_init_bias, inertia, in).    role(aba_init_bias, twist, in).  role(aba_init_bias, qd, in).
role(aba_init_bias, pa, out).        role(aba_init_bias, bias, out).
role(aba_factor, ia, in).            role(aba_factor, u_vec, out).    role(aba_factor, dinv, out).
role(aba_project_u, pa, in).         role(aba_project_u, tau, in).    role(aba_project_u, u, out).
role(aba_ia_to_parent, rel, in).     role(aba_ia_to_parent, ia, in).  role(aba_ia_to_parent, u_vec, in).
role(aba_ia_to_parent, dinv, in).    role(aba_ia_to_parent, ia_red, out).
role(aba_ia_to_parent, parent_ia, acc).
role(aba_pa_to_parent, rel, in).     role(aba_pa_to_parent, pa, in).  role(aba_pa_to_parent, ia_red, in).
role(aba_pa_to_parent, bias, in).    role(aba_pa_to_parent, u_vec, in). role(aba_pa_to_parent, dinv, in).
role(aba_pa_to_parent, u, in).       role(aba_pa_to_parent, parent_pa, acc).
role(zero_matrix, out, out).         role(zero_vector, out, out).
% the operators of policy_closed_chain.lp
role(kkt_directions, dir, in). role(kkt_directions, pose_of, in). role(kkt_directions, out, out).
role(kkt_entry, dir, in). role(kkt_entry, col, in). role(kkt_entry, out, acc).
role(kkt_residual, dir, in). role(kkt_residual, pose_of, in). role(kkt_residual, pose_wrt, in).
role(kkt_residual, pose_seg_of, in). role(kkt_residual, pose_seg_wrt, in). role(kkt_residual, acc_of, in).
role(kkt_residual, acc_wrt, in). role(kkt_residual, twist_of, in). role(kkt_residual, twist_wrt, in).
role(kkt_residual, out, out).
role(kkt_solve, jac, in). role(kkt_solve, minv, in). role(kkt_solve, rhs, in).
role(kkt_solve, lambda, out). role(kkt_solve, dq, out).
role(kkt_correct, in, in). role(kkt_correct, out, acc).
% the operators of policy_constraint_solve.lp
role(constraint_solve_policy, lmat, in).  role(constraint_solve_policy, evec, in).
role(constraint_solve_policy, rhs, in).   role(constraint_solve_policy, param, in).
role(constraint_solve_policy, out, out).  role(constraint_solve_policy, status, out).
% the operators of policy_frame.lp
role(twist_root, parent, in).        role(twist_root, col, in).       role(twist_root, qd, in).
role(twist_root, out, out).
role(screw_copy, in, in).            role(screw_copy, out, out).
role(acc_root, parent, in).          role(acc_root, twist, in).       role(acc_root, col, in).
role(acc_root, qd, in).              role(acc_root, qdd, in).         role(acc_root, out, out).
role(inertia_to_root, pose, in).     role(inertia_to_root, inertia, in). role(inertia_to_root, out, out).
role(wrench_add, child, in).         role(wrench_add, parent, acc).
role(joint_torque_root, col, in).    role(joint_torque_root, wrench, in). role(joint_torque_root, out, out).
role(aba_init_root, inertia, in).    role(aba_init_root, twist, in).  role(aba_init_root, col, in).
role(aba_init_root, qd, in).         role(aba_init_root, ia, out).    role(aba_init_root, pa, out).
role(aba_init_root, bias, out).
role(aba_project_root, ia, in).      role(aba_project_root, pa, in).  role(aba_project_root, col, in).
role(aba_project_root, tau, in).     role(aba_project_root, u_vec, out). role(aba_project_root, dinv, out).
role(aba_project_root, u, out).
role(aba_to_parent_root, ia, in).    role(aba_to_parent_root, pa, in). role(aba_to_parent_root, bias, in).
role(aba_to_parent_root, u_vec, in). role(aba_to_parent_root, dinv, in). role(aba_to_parent_root, u, in).
role(aba_to_parent_root, parent_ia, acc). role(aba_to_parent_root, parent_pa, acc).
role(aba_accel_root, parent, in).    role(aba_accel_root, bias, in).  role(aba_accel_root, u_vec, in).
role(aba_accel_root, dinv, in).      role(aba_accel_root, u, in).     role(aba_accel_root, col, in).
role(aba_accel_root, out, out).      role(aba_accel_root, qdd, out).
% the operators of regressor.lp
role(body_regressor, twist, in).     role(body_regressor, acc, in).   role(body_regressor, out, out).
role(regressor_to_parent, rel, in).  role(regressor_to_parent, child, in). role(regressor_to_parent, out, out).
role(regressor_row, cols, in).       role(regressor_row, out, out).
% the operators of root_motion.lp
role(root_twist, parent, in).        role(root_twist, col, in).       role(root_twist, qd, in).
role(root_twist, out, out).
role(column_rates, twist, in).       role(column_rates, col, in).     role(column_rates, out, out).
role(root_acc, parent, in).          role(root_acc, col, in).         role(root_acc, rate, in).
role(root_acc, qd, in).              role(root_acc, qdd, in).         role(root_acc, out, out).
% the operators of world.lp
role(inertia_to_world, pose, in).    role(inertia_to_world, inertia, in). role(inertia_to_world, out, out).
role(world_twist, parent, in).       role(world_twist, col, in).      role(world_twist, qd, in).
role(world_twist, out, out).
role(world_dcols, twist, in).        role(world_dcols, col, in).      role(world_dcols, out, out).
role(body_in_world, pose, in).       role(body_in_world, inertia, in). role(body_in_world, twist, in).
role(body_in_world, out, out).       role(body_in_world, out_variation, out).
role(inertia_add, child, in).        role(inertia_add, parent, acc).
role(variation_add, child, in).      role(variation_add, parent, acc).
role(inertia_cols, inertia, in).     role(inertia_cols, col, in).     role(inertia_cols, out, out).
role(variation_cols, inertia, in).   role(variation_cols, variation, in). role(variation_cols, col, in).
role(variation_cols, dcol, in).      role(variation_cols, out, out).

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
