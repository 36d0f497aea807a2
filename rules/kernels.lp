% kernels.lp -- the dyn2b kernel catalogue (written by dyn2b/tools/kernels.py; do not edit).
%
%   kernel(K, Header, Arity): dyn2b function K is declared in dyn2b/include/dyn2b/Header and
%                             takes Arity parameters.
%   kernel_source(K, File): K is defined in dyn2b/src/File (compiled and linked when called).
%   joint_kernel(Family, Kind, Axis, K): K is kernel Family for a joint of kind Kind (revolute_cs:
%                             a revolute joint given cos and sin of its angle) about or along
%                             principal axis Axis (x, y, z), a general axis it takes as a
%                             parameter (general), or none (a joint of several DoF).
%   axis_param(K, I):          K's parameter I (0: the first) is the unit axis of a general joint.

kernel(dyn2b_aba_accel_free, "free.h", 7).
kernel(dyn2b_aba_accel_from_parent, "aba.h", 4).
kernel(dyn2b_aba_accel_spherical, "spherical.h", 8).
kernel(dyn2b_aba_bias_init, "aba.h", 4).
kernel(dyn2b_aba_bias_to_parent, "aba.h", 7).
kernel(dyn2b_aba_factor_free, "free.h", 2).
kernel(dyn2b_aba_free_to_parent, "free.h", 4).
kernel(dyn2b_aba_project, "aba.h", 4).
kernel(dyn2b_aba_project_free, "free.h", 5).
kernel(dyn2b_aba_project_prismatic, "aba.h", 4).
kernel(dyn2b_aba_project_prismatic_x, "aba.h", 3).
kernel(dyn2b_aba_project_prismatic_y, "aba.h", 3).
kernel(dyn2b_aba_project_prismatic_z, "aba.h", 3).
kernel(dyn2b_aba_project_revolute, "aba.h", 4).
kernel(dyn2b_aba_project_revolute_x, "aba.h", 3).
kernel(dyn2b_aba_project_revolute_y, "aba.h", 3).
kernel(dyn2b_aba_project_revolute_z, "aba.h", 3).
kernel(dyn2b_aba_project_spherical, "spherical.h", 6).
kernel(dyn2b_aba_project_u_free, "free.h", 3).
kernel(dyn2b_aba_qdd, "aba.h", 4).
kernel(dyn2b_aba_reduce, "aba.h", 4).
kernel(dyn2b_aba_reduce_prismatic_x, "aba.h", 4).
kernel(dyn2b_aba_reduce_prismatic_y, "aba.h", 4).
kernel(dyn2b_aba_reduce_prismatic_z, "aba.h", 4).
kernel(dyn2b_aba_reduce_revolute_x, "aba.h", 4).
kernel(dyn2b_aba_reduce_revolute_y, "aba.h", 4).
kernel(dyn2b_aba_reduce_revolute_z, "aba.h", 4).
kernel(dyn2b_aba_to_parent_spherical, "spherical.h", 9).
kernel(dyn2b_aba_u, "aba.h", 3).
kernel(dyn2b_abi_acc_blocks, "aba.h", 4).
kernel(dyn2b_abi_from_rbi, "aba.h", 2).
kernel(dyn2b_abi_rotate_axis_blocks, "aba.h", 7).
kernel(dyn2b_abi_rotate_sym, "aba.h", 3).
kernel(dyn2b_abi_set_blocks, "aba.h", 4).
kernel(dyn2b_abi_to_parent, "aba.h", 3).
kernel(dyn2b_abi_to_parent_acc, "aba.h", 3).
kernel(dyn2b_abi_to_parent_acc_revolute_cs_x, "aba.h", 5).
kernel(dyn2b_abi_to_parent_acc_revolute_cs_y, "aba.h", 5).
kernel(dyn2b_abi_to_parent_acc_revolute_cs_z, "aba.h", 5).
kernel(dyn2b_abi_to_parent_acc_revolute_x, "aba.h", 3).
kernel(dyn2b_abi_to_parent_acc_revolute_y, "aba.h", 3).
kernel(dyn2b_abi_to_parent_acc_revolute_z, "aba.h", 3).
kernel(dyn2b_abi_to_parent_blocks, "aba.h", 5).
kernel(dyn2b_abi_translate_blocks, "aba.h", 5).
kernel(dyn2b_acc_add_joint_bias_free, "free.h", 3).
kernel(dyn2b_acc_add_joint_bias_prismatic, "joint.h", 4).
kernel(dyn2b_acc_add_joint_bias_prismatic_x, "joint.h", 3).
kernel(dyn2b_acc_add_joint_bias_prismatic_y, "joint.h", 3).
kernel(dyn2b_acc_add_joint_bias_prismatic_z, "joint.h", 3).
kernel(dyn2b_acc_add_joint_bias_revolute, "joint.h", 4).
kernel(dyn2b_acc_add_joint_bias_revolute_x, "joint.h", 3).
kernel(dyn2b_acc_add_joint_bias_revolute_y, "joint.h", 3).
kernel(dyn2b_acc_add_joint_bias_revolute_z, "joint.h", 3).
kernel(dyn2b_acc_add_joint_bias_spherical, "spherical.h", 3).
kernel(dyn2b_block_coupling, "grasps.h", 9).
kernel(dyn2b_block_coupling_diagonal, "grasps.h", 6).
kernel(dyn2b_block_coupling_free, "grasps.h", 9).
kernel(dyn2b_block_coupling_free_diagonal, "grasps.h", 6).
kernel(dyn2b_block_energy, "grasps.h", 8).
kernel(dyn2b_block_energy_free, "grasps.h", 5).
kernel(dyn2b_block_energy_root, "grasps.h", 4).
kernel(dyn2b_block_to_parent, "grasps.h", 7).
kernel(dyn2b_block_u, "grasps.h", 4).
kernel(dyn2b_block_u_free, "grasps.h", 4).
kernel(dyn2b_body_in_world, "momentum.h", 5).
kernel(dyn2b_body_regressor, "regressor.h", 3).
kernel(dyn2b_body_wrench_derivative, "deriv.h", 5).
kernel(dyn2b_body_wrench_derivative_h, "deriv.h", 6).
kernel(dyn2b_centroidal_cols, "momentum.h", 5).
kernel(dyn2b_centroidal_dcols, "momentum.h", 8).
kernel(dyn2b_centroidal_momentum, "momentum.h", 3).
kernel(dyn2b_chol6_form, "free.h", 3).
kernel(dyn2b_chol6_solve, "free.h", 3).
kernel(dyn2b_cholesky_solve, "dense.h", 3).
kernel(dyn2b_cholesky_solve_checked, "dense.h", 4).
kernel(dyn2b_cholesky_solve_nan, "dense.h", 3).
kernel(dyn2b_classical_acceleration_local, "framerates.h", 3).
kernel(dyn2b_classical_acceleration_local_offset, "framerates.h", 4).
kernel(dyn2b_classical_acceleration_local_world_aligned, "framerates.h", 4).
kernel(dyn2b_classical_acceleration_local_world_aligned_offset, "framerates.h", 5).
kernel(dyn2b_classical_drift, "screw.h", 2).
kernel(dyn2b_column_rates_n, "framerates.h", 4).
kernel(dyn2b_column_scale_add, "wholebody.h", 5).
kernel(dyn2b_com_add, "wholebody.h", 2).
kernel(dyn2b_com_column, "wholebody.h", 5).
kernel(dyn2b_com_columns_free, "wholebody.h", 5).
kernel(dyn2b_com_columns_n, "wholebody.h", 6).
kernel(dyn2b_com_segment, "wholebody.h", 3).
kernel(dyn2b_com_total, "wholebody.h", 3).
kernel(dyn2b_constraint_energy_spherical, "spherical.h", 6).
kernel(dyn2b_contact_after, "contact.h", 7).
kernel(dyn2b_contact_back, "contact.h", 7).
kernel(dyn2b_contact_block, "contact.h", 10).
kernel(dyn2b_contact_rows, "contact.h", 7).
kernel(dyn2b_contact_velocity, "contact.h", 8).
kernel(dyn2b_copy_n, "common.h", 3).
kernel(dyn2b_coriolis_cols, "momentum.h", 7).
kernel(dyn2b_coriolis_entries_down, "momentum.h", 8).
kernel(dyn2b_coriolis_entries_up, "momentum.h", 6).
kernel(dyn2b_cross_force_e, "deriv.h", 4).
kernel(dyn2b_cross_motion_e, "deriv.h", 4).
kernel(dyn2b_d_cross_force_add, "deriv.h", 3).
kernel(dyn2b_d_inertia_mul, "deriv.h", 3).
kernel(dyn2b_d_twist_to_child, "deriv.h", 3).
kernel(dyn2b_d_wrench_to_parent, "deriv.h", 3).
kernel(dyn2b_damped_solve, "solve_policy.h", 5).
kernel(dyn2b_derivative_outward, "deriv.h", 7).
kernel(dyn2b_derivative_outward_block, "deriv.h", 11).
kernel(dyn2b_derivative_outward_e, "deriv.h", 8).
kernel(dyn2b_derivative_outward_e_block, "deriv.h", 12).
kernel(dyn2b_derivative_seed_to_parent, "deriv.h", 5).
kernel(dyn2b_derivative_seed_to_parent_e, "deriv.h", 6).
kernel(dyn2b_derivative_to_parent, "deriv.h", 3).
kernel(dyn2b_derivative_to_parent_acc, "deriv.h", 3).
kernel(dyn2b_derivative_to_parent_acc_block, "deriv.h", 3).
kernel(dyn2b_dinv3_form, "spherical.h", 3).
kernel(dyn2b_driver_to_parent_spherical, "spherical.h", 6).
kernel(dyn2b_energy_sum, "energy.h", 3).
kernel(dyn2b_frame_acc_terms, "framerates.h", 10).
kernel(dyn2b_frame_acceleration_derivatives_local, "framerates.h", 13).
kernel(dyn2b_frame_acceleration_derivatives_world, "framerates.h", 12).
kernel(dyn2b_frame_velocity_derivatives_local, "framerates.h", 7).
kernel(dyn2b_frame_velocity_derivatives_world, "framerates.h", 7).
kernel(dyn2b_free_axis, "deriv.h", 1).
kernel(dyn2b_free_pose, "free.h", 2).
kernel(dyn2b_free_screw, "deriv.h", 2).
kernel(dyn2b_grasp_cut_directions, "grasps.h", 5).
kernel(dyn2b_grasp_distribute, "grasps.h", 5).
kernel(dyn2b_grasp_drift, "grasps.h", 7).
kernel(dyn2b_inertia_add, "inertia.h", 3).
kernel(dyn2b_inertia_cols, "momentum.h", 4).
kernel(dyn2b_inertia_column_free, "wholebody.h", 2).
kernel(dyn2b_inertia_column_prismatic, "wholebody.h", 3).
kernel(dyn2b_inertia_column_prismatic_x, "wholebody.h", 2).
kernel(dyn2b_inertia_column_prismatic_y, "wholebody.h", 2).
kernel(dyn2b_inertia_column_prismatic_z, "wholebody.h", 2).
kernel(dyn2b_inertia_column_revolute, "wholebody.h", 3).
kernel(dyn2b_inertia_column_revolute_x, "wholebody.h", 2).
kernel(dyn2b_inertia_column_revolute_y, "wholebody.h", 2).
kernel(dyn2b_inertia_column_revolute_z, "wholebody.h", 2).
kernel(dyn2b_inertia_column_spherical, "wholebody.h", 2).
kernel(dyn2b_inertia_com, "momentum.h", 3).
kernel(dyn2b_inertia_copy, "wholebody.h", 2).
kernel(dyn2b_inertia_from_com, "inertia.h", 5).
kernel(dyn2b_inertia_mul_twist, "inertia.h", 3).
kernel(dyn2b_inertia_to_parent, "inertia.h", 3).
kernel(dyn2b_inertia_to_parent_acc, "wholebody.h", 3).
kernel(dyn2b_inertia_to_world, "momentum.h", 3).
kernel(dyn2b_jacobian_column_local, "wholebody.h", 4).
kernel(dyn2b_jacobian_column_local_world_aligned, "wholebody.h", 4).
kernel(dyn2b_jacobian_column_world, "wholebody.h", 3).
kernel(dyn2b_jacobian_columns_free_local, "wholebody.h", 4).
kernel(dyn2b_jacobian_columns_free_local_world_aligned, "wholebody.h", 4).
kernel(dyn2b_jacobian_columns_free_world, "wholebody.h", 3).
kernel(dyn2b_jacobian_columns_n_local, "wholebody.h", 5).
kernel(dyn2b_jacobian_columns_n_local_world_aligned, "wholebody.h", 5).
kernel(dyn2b_jacobian_columns_n_world, "wholebody.h", 4).
kernel(dyn2b_jacobian_dot_local, "framerates.h", 7).
kernel(dyn2b_jacobian_dot_local_world_aligned, "framerates.h", 7).
kernel(dyn2b_jacobian_dot_world, "framerates.h", 4).
kernel(dyn2b_jacobian_store, "wholebody.h", 3).
kernel(dyn2b_joint_column_free, "wholebody.h", 2).
kernel(dyn2b_joint_column_prismatic, "wholebody.h", 3).
kernel(dyn2b_joint_column_prismatic_x, "wholebody.h", 2).
kernel(dyn2b_joint_column_prismatic_y, "wholebody.h", 2).
kernel(dyn2b_joint_column_prismatic_z, "wholebody.h", 2).
kernel(dyn2b_joint_column_revolute, "wholebody.h", 3).
kernel(dyn2b_joint_column_revolute_x, "wholebody.h", 2).
kernel(dyn2b_joint_column_revolute_y, "wholebody.h", 2).
kernel(dyn2b_joint_column_revolute_z, "wholebody.h", 2).
kernel(dyn2b_joint_column_spherical, "wholebody.h", 2).
kernel(dyn2b_joint_torque_free, "free.h", 2).
kernel(dyn2b_joint_torque_prismatic, "joint.h", 2).
kernel(dyn2b_joint_torque_prismatic_x, "joint.h", 1).
kernel(dyn2b_joint_torque_prismatic_y, "joint.h", 1).
kernel(dyn2b_joint_torque_prismatic_z, "joint.h", 1).
kernel(dyn2b_joint_torque_revolute, "joint.h", 2).
kernel(dyn2b_joint_torque_revolute_x, "joint.h", 1).
kernel(dyn2b_joint_torque_revolute_y, "joint.h", 1).
kernel(dyn2b_joint_torque_revolute_z, "joint.h", 1).
kernel(dyn2b_joint_torque_spherical, "spherical.h", 2).
kernel(dyn2b_kinetic_energy_acc, "energy.h", 3).
kernel(dyn2b_kkt_directions, "grasps.h", 4).
kernel(dyn2b_kkt_entry, "grasps.h", 8).
kernel(dyn2b_kkt_residual, "grasps.h", 11).
kernel(dyn2b_loop_axis_world, "loops.h", 3).
kernel(dyn2b_loop_error_point_contact, "loops.h", 3).
kernel(dyn2b_loop_error_prismatic, "loops.h", 4).
kernel(dyn2b_loop_error_revolute, "loops.h", 4).
kernel(dyn2b_loop_error_weld, "loops.h", 3).
kernel(dyn2b_ltl_factor, "contact.h", 4).
kernel(dyn2b_m3_cross_left, "common.h", 3).
kernel(dyn2b_m3_cross_right, "common.h", 3).
kernel(dyn2b_m3_mul, "common.h", 3).
kernel(dyn2b_m3_mul_v, "common.h", 3).
kernel(dyn2b_m3_rotate, "common.h", 3).
kernel(dyn2b_m3t_mul_v, "common.h", 3).
kernel(dyn2b_mass_block_free, "wholebody.h", 3).
kernel(dyn2b_mass_block_spherical, "wholebody.h", 3).
kernel(dyn2b_mass_entries_free, "wholebody.h", 5).
kernel(dyn2b_mass_entries_spherical, "wholebody.h", 5).
kernel(dyn2b_mass_entry_free, "wholebody.h", 4).
kernel(dyn2b_mat_neg_mul, "deriv.h", 4).
kernel(dyn2b_minv_column_to_parent, "deriv.h", 5).
kernel(dyn2b_minv_project_e, "deriv.h", 5).
kernel(dyn2b_minv_row, "deriv.h", 7).
kernel(dyn2b_minv_row_e, "deriv.h", 8).
kernel(dyn2b_minv_u, "deriv.h", 3).
kernel(dyn2b_minv_u_e, "deriv.h", 4).
kernel(dyn2b_momentum_acc, "momentum.h", 4).
kernel(dyn2b_momentum_rate_acc, "momentum.h", 6).
kernel(dyn2b_pivot, "common.h", 1).
kernel(dyn2b_pose_compose, "pose.h", 3).
kernel(dyn2b_pose_compose_free, "free.h", 3).
kernel(dyn2b_pose_compose_inverse, "pose.h", 3).
kernel(dyn2b_pose_compose_prismatic, "joint.h", 4).
kernel(dyn2b_pose_compose_prismatic_x, "joint.h", 3).
kernel(dyn2b_pose_compose_prismatic_y, "joint.h", 3).
kernel(dyn2b_pose_compose_prismatic_z, "joint.h", 3).
kernel(dyn2b_pose_compose_revolute, "joint.h", 4).
kernel(dyn2b_pose_compose_revolute_cs, "joint.h", 5).
kernel(dyn2b_pose_compose_revolute_cs_x, "joint.h", 4).
kernel(dyn2b_pose_compose_revolute_cs_y, "joint.h", 4).
kernel(dyn2b_pose_compose_revolute_cs_z, "joint.h", 4).
kernel(dyn2b_pose_compose_revolute_x, "joint.h", 3).
kernel(dyn2b_pose_compose_revolute_y, "joint.h", 3).
kernel(dyn2b_pose_compose_revolute_z, "joint.h", 3).
kernel(dyn2b_pose_compose_spherical, "spherical.h", 3).
kernel(dyn2b_pose_identity, "pose.h", 1).
kernel(dyn2b_pose_inverse, "pose.h", 2).
kernel(dyn2b_potential_energy_acc, "energy.h", 4).
kernel(dyn2b_prismatic_pose, "joint.h", 3).
kernel(dyn2b_prismatic_pose_x, "joint.h", 2).
kernel(dyn2b_prismatic_pose_y, "joint.h", 2).
kernel(dyn2b_prismatic_pose_z, "joint.h", 2).
kernel(dyn2b_quat_to_rot, "free.h", 2).
kernel(dyn2b_rate_store, "framerates.h", 3).
kernel(dyn2b_regressor_row_entry, "regressor.h", 4).
kernel(dyn2b_regressor_row_prismatic, "regressor.h", 4).
kernel(dyn2b_regressor_row_prismatic_x, "regressor.h", 3).
kernel(dyn2b_regressor_row_prismatic_y, "regressor.h", 3).
kernel(dyn2b_regressor_row_prismatic_z, "regressor.h", 3).
kernel(dyn2b_regressor_row_revolute, "regressor.h", 4).
kernel(dyn2b_regressor_row_revolute_x, "regressor.h", 3).
kernel(dyn2b_regressor_row_revolute_y, "regressor.h", 3).
kernel(dyn2b_regressor_row_revolute_z, "regressor.h", 3).
kernel(dyn2b_regressor_rows_free, "regressor.h", 3).
kernel(dyn2b_regressor_rows_spherical, "regressor.h", 3).
kernel(dyn2b_regressor_to_parent, "regressor.h", 3).
kernel(dyn2b_restitution_check, "contact.h", 1).
kernel(dyn2b_restitution_factor, "contact.h", 1).
kernel(dyn2b_revolute_cs_pose, "joint.h", 4).
kernel(dyn2b_revolute_cs_pose_x, "joint.h", 3).
kernel(dyn2b_revolute_cs_pose_y, "joint.h", 3).
kernel(dyn2b_revolute_cs_pose_z, "joint.h", 3).
kernel(dyn2b_revolute_pose, "joint.h", 3).
kernel(dyn2b_revolute_pose_x, "joint.h", 2).
kernel(dyn2b_revolute_pose_y, "joint.h", 2).
kernel(dyn2b_revolute_pose_z, "joint.h", 2).
kernel(dyn2b_rnea_body_wrench, "inertia.h", 4).
kernel(dyn2b_root_aba_accel, "rootframe.h", 7).
kernel(dyn2b_root_aba_init, "rootframe.h", 7).
kernel(dyn2b_root_aba_project, "rootframe.h", 7).
kernel(dyn2b_root_aba_to_parent, "rootframe.h", 8).
kernel(dyn2b_root_acc, "rootframe.h", 6).
kernel(dyn2b_root_acc_n, "framerates.h", 7).
kernel(dyn2b_root_twist, "rootframe.h", 4).
kernel(dyn2b_root_twist_n, "framerates.h", 5).
kernel(dyn2b_root_wrench_add, "rootframe.h", 2).
kernel(dyn2b_screw_add, "screw.h", 3).
kernel(dyn2b_screw_copy, "screw.h", 2).
kernel(dyn2b_screw_cross_force, "screw.h", 3).
kernel(dyn2b_screw_cross_motion, "screw.h", 3).
kernel(dyn2b_screw_dot, "screw.h", 2).
kernel(dyn2b_screw_dot_child, "screw.h", 3).
kernel(dyn2b_screw_negate, "wholebody.h", 1).
kernel(dyn2b_screw_scale_add, "screw.h", 3).
kernel(dyn2b_screw_swap, "screw.h", 2).
kernel(dyn2b_screw_zero, "screw.h", 1).
kernel(dyn2b_screws_to_parent, "linalg.h", 4).
kernel(dyn2b_seed_position, "deriv.h", 5).
kernel(dyn2b_seed_position_e, "deriv.h", 6).
kernel(dyn2b_seed_position_free, "deriv.h", 9).
kernel(dyn2b_seed_velocity, "deriv.h", 4).
kernel(dyn2b_seed_velocity_e, "deriv.h", 5).
kernel(dyn2b_seed_velocity_free, "deriv.h", 7).
kernel(dyn2b_sincos, "trig.h", 3).
kernel(dyn2b_sincos2, "trig.h", 3).
kernel(dyn2b_sincos_lanes, "trig.h", 4).
kernel(dyn2b_sincos_n, "trig.h", 4).
kernel(dyn2b_solve_general, "linalg.h", 4).
kernel(dyn2b_solve_lstsq, "linalg.h", 6).
kernel(dyn2b_solve_spd, "linalg.h", 3).
kernel(dyn2b_spd_inverse, "deriv.h", 4).
kernel(dyn2b_spherical_pose, "spherical.h", 2).
kernel(dyn2b_svd_solve, "solve_policy.h", 5).
kernel(dyn2b_torque_block_free, "deriv.h", 3).
kernel(dyn2b_torque_column_free, "deriv.h", 3).
kernel(dyn2b_torque_row_block, "deriv.h", 3).
kernel(dyn2b_torque_row_e_block, "deriv.h", 4).
kernel(dyn2b_twist_add_free, "free.h", 2).
kernel(dyn2b_twist_add_prismatic, "joint.h", 3).
kernel(dyn2b_twist_add_prismatic_x, "joint.h", 2).
kernel(dyn2b_twist_add_prismatic_y, "joint.h", 2).
kernel(dyn2b_twist_add_prismatic_z, "joint.h", 2).
kernel(dyn2b_twist_add_revolute, "joint.h", 3).
kernel(dyn2b_twist_add_revolute_x, "joint.h", 2).
kernel(dyn2b_twist_add_revolute_y, "joint.h", 2).
kernel(dyn2b_twist_add_revolute_z, "joint.h", 2).
kernel(dyn2b_twist_add_spherical, "spherical.h", 2).
kernel(dyn2b_twist_to_child, "screw.h", 3).
kernel(dyn2b_twist_to_parent, "screw.h", 3).
kernel(dyn2b_twists_to_child, "linalg.h", 4).
kernel(dyn2b_twists_to_parent, "linalg.h", 4).
kernel(dyn2b_u_minus_ut_spherical, "spherical.h", 4).
kernel(dyn2b_v3_copy, "spherical.h", 2).
kernel(dyn2b_v3_cross, "common.h", 3).
kernel(dyn2b_v3_cross_e, "deriv.h", 4).
kernel(dyn2b_v3_dot, "common.h", 2).
kernel(dyn2b_variation_add, "momentum.h", 2).
kernel(dyn2b_variation_cols, "momentum.h", 6).
kernel(dyn2b_variation_mul, "momentum.h", 3).
kernel(dyn2b_world_b_mul_add, "deriv.h", 3).
kernel(dyn2b_world_body, "deriv.h", 9).
kernel(dyn2b_world_composite_up, "deriv.h", 6).
kernel(dyn2b_world_dcols, "momentum.h", 4).
kernel(dyn2b_world_entry_down, "deriv.h", 8).
kernel(dyn2b_world_entry_down_n, "deriv.h", 11).
kernel(dyn2b_world_entry_self_n, "deriv.h", 8).
kernel(dyn2b_world_entry_up, "deriv.h", 5).
kernel(dyn2b_world_entry_up_n, "deriv.h", 8).
kernel(dyn2b_world_force, "deriv.h", 11).
kernel(dyn2b_world_force_n, "deriv.h", 12).
kernel(dyn2b_world_seed, "deriv.h", 7).
kernel(dyn2b_world_seed_n, "deriv.h", 8).
kernel(dyn2b_world_seed_rest, "deriv.h", 6).
kernel(dyn2b_world_seed_rest_n, "deriv.h", 7).
kernel(dyn2b_world_twist, "momentum.h", 5).
kernel(dyn2b_world_twist_rest, "momentum.h", 4).
kernel(dyn2b_world_variation, "momentum.h", 3).
kernel(dyn2b_wrench_to_child, "screw.h", 3).
kernel(dyn2b_wrench_to_parent, "screw.h", 3).
kernel(dyn2b_wrench_to_parent_acc, "screw.h", 3).
kernel(dyn2b_wrench_to_parent_n, "wholebody.h", 4).
kernel(dyn2b_wrenches_to_child, "linalg.h", 4).
kernel(dyn2b_wrenches_to_parent, "momentum.h", 5).
kernel(dyn2b_zero_n, "common.h", 2).

kernel_source(dyn2b_screws_to_parent, "linalg.c").
kernel_source(dyn2b_solve_general, "linalg.c").
kernel_source(dyn2b_solve_lstsq, "linalg.c").
kernel_source(dyn2b_solve_spd, "linalg.c").
kernel_source(dyn2b_twists_to_child, "linalg.c").
kernel_source(dyn2b_twists_to_parent, "linalg.c").
kernel_source(dyn2b_wrenches_to_child, "linalg.c").

joint_kernel(aba_accel, free, none, dyn2b_aba_accel_free).
joint_kernel(aba_accel, spherical, none, dyn2b_aba_accel_spherical).
joint_kernel(aba_factor, free, none, dyn2b_aba_factor_free).
joint_kernel(aba_to_parent, free, none, dyn2b_aba_free_to_parent).
joint_kernel(aba_project, free, none, dyn2b_aba_project_free).
joint_kernel(aba_project, prismatic, general, dyn2b_aba_project_prismatic).
joint_kernel(aba_project, prismatic, x, dyn2b_aba_project_prismatic_x).
joint_kernel(aba_project, prismatic, y, dyn2b_aba_project_prismatic_y).
joint_kernel(aba_project, prismatic, z, dyn2b_aba_project_prismatic_z).
joint_kernel(aba_project, revolute, general, dyn2b_aba_project_revolute).
joint_kernel(aba_project, revolute, x, dyn2b_aba_project_revolute_x).
joint_kernel(aba_project, revolute, y, dyn2b_aba_project_revolute_y).
joint_kernel(aba_project, revolute, z, dyn2b_aba_project_revolute_z).
joint_kernel(aba_project, spherical, none, dyn2b_aba_project_spherical).
joint_kernel(aba_project_u, free, none, dyn2b_aba_project_u_free).
joint_kernel(aba_reduce, prismatic, x, dyn2b_aba_reduce_prismatic_x).
joint_kernel(aba_reduce, prismatic, y, dyn2b_aba_reduce_prismatic_y).
joint_kernel(aba_reduce, prismatic, z, dyn2b_aba_reduce_prismatic_z).
joint_kernel(aba_reduce, revolute, x, dyn2b_aba_reduce_revolute_x).
joint_kernel(aba_reduce, revolute, y, dyn2b_aba_reduce_revolute_y).
joint_kernel(aba_reduce, revolute, z, dyn2b_aba_reduce_revolute_z).
joint_kernel(aba_to_parent, spherical, none, dyn2b_aba_to_parent_spherical).
joint_kernel(abi_to_parent_acc, revolute_cs, x, dyn2b_abi_to_parent_acc_revolute_cs_x).
joint_kernel(abi_to_parent_acc, revolute_cs, y, dyn2b_abi_to_parent_acc_revolute_cs_y).
joint_kernel(abi_to_parent_acc, revolute_cs, z, dyn2b_abi_to_parent_acc_revolute_cs_z).
joint_kernel(abi_to_parent_acc, revolute, x, dyn2b_abi_to_parent_acc_revolute_x).
joint_kernel(abi_to_parent_acc, revolute, y, dyn2b_abi_to_parent_acc_revolute_y).
joint_kernel(abi_to_parent_acc, revolute, z, dyn2b_abi_to_parent_acc_revolute_z).
joint_kernel(acc_add_joint_bias, free, none, dyn2b_acc_add_joint_bias_free).
joint_kernel(acc_add_joint_bias, prismatic, general, dyn2b_acc_add_joint_bias_prismatic).
joint_kernel(acc_add_joint_bias, prismatic, x, dyn2b_acc_add_joint_bias_prismatic_x).
joint_kernel(acc_add_joint_bias, prismatic, y, dyn2b_acc_add_joint_bias_prismatic_y).
joint_kernel(acc_add_joint_bias, prismatic, z, dyn2b_acc_add_joint_bias_prismatic_z).
joint_kernel(acc_add_joint_bias, revolute, general, dyn2b_acc_add_joint_bias_revolute).
joint_kernel(acc_add_joint_bias, revolute, x, dyn2b_acc_add_joint_bias_revolute_x).
joint_kernel(acc_add_joint_bias, revolute, y, dyn2b_acc_add_joint_bias_revolute_y).
joint_kernel(acc_add_joint_bias, revolute, z, dyn2b_acc_add_joint_bias_revolute_z).
joint_kernel(acc_add_joint_bias, spherical, none, dyn2b_acc_add_joint_bias_spherical).
joint_kernel(block_coupling, free, none, dyn2b_block_coupling_free).
joint_kernel(block_coupling_diagonal, free, none, dyn2b_block_coupling_free_diagonal).
joint_kernel(block_energy, free, none, dyn2b_block_energy_free).
joint_kernel(block_u, free, none, dyn2b_block_u_free).
joint_kernel(com_columns, free, none, dyn2b_com_columns_free).
joint_kernel(constraint_energy, spherical, none, dyn2b_constraint_energy_spherical).
joint_kernel(driver_to_parent, spherical, none, dyn2b_driver_to_parent_spherical).
joint_kernel(joint_axis, free, none, dyn2b_free_axis).
joint_kernel(joint_pose, free, none, dyn2b_free_pose).
joint_kernel(joint_screw, free, none, dyn2b_free_screw).
joint_kernel(inertia_column, free, none, dyn2b_inertia_column_free).
joint_kernel(inertia_column, prismatic, general, dyn2b_inertia_column_prismatic).
joint_kernel(inertia_column, prismatic, x, dyn2b_inertia_column_prismatic_x).
joint_kernel(inertia_column, prismatic, y, dyn2b_inertia_column_prismatic_y).
joint_kernel(inertia_column, prismatic, z, dyn2b_inertia_column_prismatic_z).
joint_kernel(inertia_column, revolute, general, dyn2b_inertia_column_revolute).
joint_kernel(inertia_column, revolute, x, dyn2b_inertia_column_revolute_x).
joint_kernel(inertia_column, revolute, y, dyn2b_inertia_column_revolute_y).
joint_kernel(inertia_column, revolute, z, dyn2b_inertia_column_revolute_z).
joint_kernel(inertia_column, spherical, none, dyn2b_inertia_column_spherical).
joint_kernel(jacobian_columns_local, free, none, dyn2b_jacobian_columns_free_local).
joint_kernel(jacobian_columns_local_world_aligned, free, none, dyn2b_jacobian_columns_free_local_world_aligned).
joint_kernel(jacobian_columns_world, free, none, dyn2b_jacobian_columns_free_world).
joint_kernel(joint_column, free, none, dyn2b_joint_column_free).
joint_kernel(joint_column, prismatic, general, dyn2b_joint_column_prismatic).
joint_kernel(joint_column, prismatic, x, dyn2b_joint_column_prismatic_x).
joint_kernel(joint_column, prismatic, y, dyn2b_joint_column_prismatic_y).
joint_kernel(joint_column, prismatic, z, dyn2b_joint_column_prismatic_z).
joint_kernel(joint_column, revolute, general, dyn2b_joint_column_revolute).
joint_kernel(joint_column, revolute, x, dyn2b_joint_column_revolute_x).
joint_kernel(joint_column, revolute, y, dyn2b_joint_column_revolute_y).
joint_kernel(joint_column, revolute, z, dyn2b_joint_column_revolute_z).
joint_kernel(joint_column, spherical, none, dyn2b_joint_column_spherical).
joint_kernel(joint_torque, free, none, dyn2b_joint_torque_free).
joint_kernel(joint_torque, prismatic, general, dyn2b_joint_torque_prismatic).
joint_kernel(joint_torque, prismatic, x, dyn2b_joint_torque_prismatic_x).
joint_kernel(joint_torque, prismatic, y, dyn2b_joint_torque_prismatic_y).
joint_kernel(joint_torque, prismatic, z, dyn2b_joint_torque_prismatic_z).
joint_kernel(joint_torque, revolute, general, dyn2b_joint_torque_revolute).
joint_kernel(joint_torque, revolute, x, dyn2b_joint_torque_revolute_x).
joint_kernel(joint_torque, revolute, y, dyn2b_joint_torque_revolute_y).
joint_kernel(joint_torque, revolute, z, dyn2b_joint_torque_revolute_z).
joint_kernel(joint_torque, spherical, none, dyn2b_joint_torque_spherical).
joint_kernel(loop_error, prismatic, general, dyn2b_loop_error_prismatic).
joint_kernel(loop_error, revolute, general, dyn2b_loop_error_revolute).
joint_kernel(mass_block, free, none, dyn2b_mass_block_free).
joint_kernel(mass_block, spherical, none, dyn2b_mass_block_spherical).
joint_kernel(mass_entries, free, none, dyn2b_mass_entries_free).
joint_kernel(mass_entries, spherical, none, dyn2b_mass_entries_spherical).
joint_kernel(mass_entry, free, none, dyn2b_mass_entry_free).
joint_kernel(pose_compose, free, none, dyn2b_pose_compose_free).
joint_kernel(pose_compose, prismatic, general, dyn2b_pose_compose_prismatic).
joint_kernel(pose_compose, prismatic, x, dyn2b_pose_compose_prismatic_x).
joint_kernel(pose_compose, prismatic, y, dyn2b_pose_compose_prismatic_y).
joint_kernel(pose_compose, prismatic, z, dyn2b_pose_compose_prismatic_z).
joint_kernel(pose_compose, revolute, general, dyn2b_pose_compose_revolute).
joint_kernel(pose_compose, revolute_cs, general, dyn2b_pose_compose_revolute_cs).
joint_kernel(pose_compose, revolute_cs, x, dyn2b_pose_compose_revolute_cs_x).
joint_kernel(pose_compose, revolute_cs, y, dyn2b_pose_compose_revolute_cs_y).
joint_kernel(pose_compose, revolute_cs, z, dyn2b_pose_compose_revolute_cs_z).
joint_kernel(pose_compose, revolute, x, dyn2b_pose_compose_revolute_x).
joint_kernel(pose_compose, revolute, y, dyn2b_pose_compose_revolute_y).
joint_kernel(pose_compose, revolute, z, dyn2b_pose_compose_revolute_z).
joint_kernel(pose_compose, spherical, none, dyn2b_pose_compose_spherical).
joint_kernel(joint_pose, prismatic, general, dyn2b_prismatic_pose).
joint_kernel(joint_pose, prismatic, x, dyn2b_prismatic_pose_x).
joint_kernel(joint_pose, prismatic, y, dyn2b_prismatic_pose_y).
joint_kernel(joint_pose, prismatic, z, dyn2b_prismatic_pose_z).
joint_kernel(regressor_row, prismatic, general, dyn2b_regressor_row_prismatic).
joint_kernel(regressor_row, prismatic, x, dyn2b_regressor_row_prismatic_x).
joint_kernel(regressor_row, prismatic, y, dyn2b_regressor_row_prismatic_y).
joint_kernel(regressor_row, prismatic, z, dyn2b_regressor_row_prismatic_z).
joint_kernel(regressor_row, revolute, general, dyn2b_regressor_row_revolute).
joint_kernel(regressor_row, revolute, x, dyn2b_regressor_row_revolute_x).
joint_kernel(regressor_row, revolute, y, dyn2b_regressor_row_revolute_y).
joint_kernel(regressor_row, revolute, z, dyn2b_regressor_row_revolute_z).
joint_kernel(regressor_rows, free, none, dyn2b_regressor_rows_free).
joint_kernel(regressor_rows, spherical, none, dyn2b_regressor_rows_spherical).
joint_kernel(joint_pose, revolute_cs, general, dyn2b_revolute_cs_pose).
joint_kernel(joint_pose, revolute_cs, x, dyn2b_revolute_cs_pose_x).
joint_kernel(joint_pose, revolute_cs, y, dyn2b_revolute_cs_pose_y).
joint_kernel(joint_pose, revolute_cs, z, dyn2b_revolute_cs_pose_z).
joint_kernel(joint_pose, revolute, general, dyn2b_revolute_pose).
joint_kernel(joint_pose, revolute, x, dyn2b_revolute_pose_x).
joint_kernel(joint_pose, revolute, y, dyn2b_revolute_pose_y).
joint_kernel(joint_pose, revolute, z, dyn2b_revolute_pose_z).
joint_kernel(seed_position, free, none, dyn2b_seed_position_free).
joint_kernel(seed_velocity, free, none, dyn2b_seed_velocity_free).
joint_kernel(joint_pose, spherical, none, dyn2b_spherical_pose).
joint_kernel(torque_block, free, none, dyn2b_torque_block_free).
joint_kernel(torque_column, free, none, dyn2b_torque_column_free).
joint_kernel(twist_add, free, none, dyn2b_twist_add_free).
joint_kernel(twist_add, prismatic, general, dyn2b_twist_add_prismatic).
joint_kernel(twist_add, prismatic, x, dyn2b_twist_add_prismatic_x).
joint_kernel(twist_add, prismatic, y, dyn2b_twist_add_prismatic_y).
joint_kernel(twist_add, prismatic, z, dyn2b_twist_add_prismatic_z).
joint_kernel(twist_add, revolute, general, dyn2b_twist_add_revolute).
joint_kernel(twist_add, revolute, x, dyn2b_twist_add_revolute_x).
joint_kernel(twist_add, revolute, y, dyn2b_twist_add_revolute_y).
joint_kernel(twist_add, revolute, z, dyn2b_twist_add_revolute_z).
joint_kernel(twist_add, spherical, none, dyn2b_twist_add_spherical).
joint_kernel(u_minus_ut, spherical, none, dyn2b_u_minus_ut_spherical).

axis_param(dyn2b_aba_project_prismatic, 1).
axis_param(dyn2b_aba_project_revolute, 1).
axis_param(dyn2b_acc_add_joint_bias_prismatic, 1).
axis_param(dyn2b_acc_add_joint_bias_revolute, 1).
axis_param(dyn2b_inertia_column_prismatic, 0).
axis_param(dyn2b_inertia_column_revolute, 0).
axis_param(dyn2b_joint_column_prismatic, 0).
axis_param(dyn2b_joint_column_revolute, 0).
axis_param(dyn2b_joint_torque_prismatic, 0).
axis_param(dyn2b_joint_torque_revolute, 0).
axis_param(dyn2b_loop_axis_world, 1).
axis_param(dyn2b_loop_error_prismatic, 2).
axis_param(dyn2b_loop_error_revolute, 2).
axis_param(dyn2b_pose_compose_prismatic, 1).
axis_param(dyn2b_pose_compose_revolute, 1).
axis_param(dyn2b_pose_compose_revolute_cs, 1).
axis_param(dyn2b_prismatic_pose, 0).
axis_param(dyn2b_regressor_row_prismatic, 0).
axis_param(dyn2b_regressor_row_revolute, 0).
axis_param(dyn2b_revolute_cs_pose, 0).
axis_param(dyn2b_revolute_pose, 0).
axis_param(dyn2b_twist_add_prismatic, 0).
axis_param(dyn2b_twist_add_revolute, 0).
