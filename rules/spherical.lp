% spherical.lp -- what kinlog derives for a spherical (ball) joint, and the error for anything else.
%
% A spherical segment's steps carry variant(C, kind, spherical) (set where each step is derived); only the
% operators below have a spherical form (dyn2b/spherical.h, the lowering's spherical macros). The
% policies' root-frame steps (policy_frame.lp) have none, so a ball joint anywhere in the robot rules
% them out.
%
%   spherical_solver(Q):   query Q runs on a robot with ball joints.
%   spherical_operator(O): operator O has a form for a spherical segment.
%   root_frame_operator(O): O is a step of policy frame: root.
%   ball_joint(J):         tree joint J is spherical.
%   error(spherical_solver, J, Q): J is a ball joint and query Q does not run with one.
%   error(spherical_step, J, O):   J is a ball joint and the query needs step O, which has no form for it.

spherical_solver(fpk; fvk; fak; rnea; nle; gravity; aba; jacobian; com; jacobian_dot; crba; regressor;
                 rnea_derivatives; aba_derivatives; minv; frame_velocity_derivatives;
                 frame_acceleration_derivatives; centroidal; coriolis; energy; impulse; hd).
spherical_operator(joint_pose; pose_joint; twist_outward; acc_outward; joint_torque; aba_init; aba_project;
                   aba_to_parent; aba_accel; joint_column; inertia_column; mass_entry; regressor_row;
                   jacobian_column; inertia_through_joint; momentum_cols_local; copy_scalar; add_scalar;
                   scale_add_scalar; joint_project; driver_to_parent; constraint_energy; constraint_coupling).
root_frame_operator(twist_root; acc_root; aba_init_root; aba_project_root; aba_to_parent_root; aba_accel_root;
                    joint_torque_root; inertia_to_root).

ball_joint(J) :- tree_joint(J), joint_kind(J, spherical).
error(spherical_solver, J, Q) :- ball_joint(J), solver(_, Q), not spherical_solver(Q).
error(spherical_step, J, O) :- ball_joint(J), needed_closure(C), closure(C, O), variant(C, kind, spherical),
                               not spherical_operator(O).
error(spherical_step, J, O) :- ball_joint(J), needed_closure(C), closure(C, O), root_frame_operator(O).
