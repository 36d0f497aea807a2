"""What the generated header says about each quantity: units and layouts (internal and at the interface),
the reference frames, the conventions line, and the paragraphs for free flyers, spherical, continuous
and mimic joints. A table from IR terms (a variable's quantity, a joint kind present in the IR) to text,
which codegen/lower.py prints.
"""

# The partial derivatives of a frame's velocity and acceleration (rules/frame_derivatives.lp), 6 x nv each.
FRAME_DERIVATIVES = {
    "frame_velocity_position_derivative": "d v / dq (Pinocchio's v_partial_dq)",
    "frame_velocity_velocity_derivative": "d v / dqd (Pinocchio's v_partial_dv, the frame Jacobian)",
    "frame_acceleration_position_derivative": "d a / dq (Pinocchio's a_partial_dq)",
    "frame_acceleration_velocity_derivative": "d a / dqd (Pinocchio's a_partial_dv)",
    "frame_acceleration_acceleration_derivative": "d a / dqdd (Pinocchio's a_partial_da, the frame Jacobian)"}
UNITS = {
    "pose": "R (3x3 row-major, unitless) then p (m): pose of the frame w.r.t. the root",
    "twist": "[angular (rad/s); linear (m/s)] in the frame's axes, reference point its origin",
    "acceleration": "[angular (rad/s^2); linear (m/s^2)], spatial acceleration, frame axes and origin",
    "wrench": "[torque (N m); force (N)] in the frame's axes, reference point its origin",
    "joint_position": "rad (revolute) or m (prismatic)",
    "joint_velocity": "rad/s or m/s",
    "joint_acceleration": "rad/s^2 or m/s^2",
    "joint_force": "N m (revolute) or N (prismatic)",
    "cholesky_factor": "Cholesky factor of a 6x6 articulated inertia (lower triangle, row-major)",
    "loop_error": "[axis misalignment (sin of the angle, 3); gap (m, 3)] in root axes; zero when the loop closes "
                  "(a weld's misalignment: the rotation between its frames; a point contact's: zero)",
    "acceleration_energy": "each constraint row's desired d . a, the frame's true acceleration a (gravity included) "
                           "along the row d (m/s^2 or rad/s^2 per unit row; drivers below)",
    "constraint_force": "magnitude of each constraint force along its row (N or N m per unit row; drivers below)",
    "joint_space_inertia": "M(q), nv x nv row-major, symmetric (kg m^2, kg m or kg by joint kinds); row and "
                           "column i are qd[i] (the joints' slices in the order of qd)",
    "jacobian": "6 x nv row-major; rows [linear (m/s); angular (rad/s)] as Pinocchio's getFrameJacobian, "
                "column i per unit qd[i]",
    "jacobian_dot": "dJ/dt, 6 x nv row-major; rows [linear; angular] as Pinocchio's getFrameJacobianTimeVariation "
                    "(m/s or rad/s per unit qd[i], per second): dJ qd + J qdd is the frame's acceleration in the "
                    "reference (spatial in WORLD and LOCAL, classical in LOCAL_WORLD_ALIGNED)",
    "classical_acceleration": "[linear (m/s^2); angular (rad/s^2)]: the acceleration of the frame's origin and the "
                              "frame's angular acceleration (Pinocchio's getFrameClassicalAcceleration)",
    **{q: f"{d} of the frame's spatial velocity v and acceleration a (gravity not included), 6 x nv row-major; "
          "rows [linear; angular], column i per unit qd[i] (a joint of several DoF in Pinocchio's tangent convention)"
       for q, d in FRAME_DERIVATIVES.items()},
    "com_jacobian": "3 x nv row-major, root axes (m per unit qd[i]): Jcom qd is the centre of mass's velocity",
    "position": "m, in root axes w.r.t. the root's origin",
    # policy frame: root (policy_frame.lp): Pinocchio's WORLD quantities
    "twist_root": "[angular (rad/s); linear (m/s)] in root axes, reference point the root's origin (policy "
                  "frame: root; Pinocchio's WORLD velocity)",
    "acceleration_root": "[angular (rad/s^2); linear (m/s^2)], spatial acceleration in root axes, reference point "
                         "the root's origin (policy frame: root; Pinocchio's WORLD acceleration)",
    "wrench_root": "[torque (N m); force (N)] in root axes, reference point the root's origin (policy frame: root)",
    "torque_regressor": "Y(q, qd, qdd), nv x 10 nj row-major (nj joints), tau = Y pi: row i is qd[i]'s, columns "
                        "10 k .. 10 k + 9 the inertial parameters of the segment joint k moves, about its frame's "
                        "origin, in its axes: [m (kg), m c (kg m, 3), Ixx, Ixy, Iyy, Ixz, Iyz, Izz (kg m^2)] "
                        "(Pinocchio's computeJointTorqueRegressor and Inertia::toDynamicParameters)",
    "mass": "kg, total mass of the bodies that move (Pinocchio's data.mass[0])",
    # whole-body dynamics (docs/wholebody.md)
    "centroidal_map": "Ag(q), 6 x nv row-major: hg = Ag qd; rows [linear (kg m/s); angular (kg m^2/s)] about the "
                      "centre of mass in root axes, column i per unit qd[i] (Pinocchio's ccrba, data.Ag)",
    "centroidal_momentum": "hg, [linear (kg m/s); angular (kg m^2/s)] momentum about the centre of mass in root axes "
                           "(Pinocchio's data.hg)",
    "centroidal_map_variation": "dAg(q, qd), 6 x nv row-major, the time derivative of Ag (Pinocchio's dccrba, "
                                "data.dAg)",
    "centroidal_momentum_variation": "dhg = Ag qdd + dAg qd, [linear (N); angular (N m)] (Pinocchio's "
                                     "computeCentroidalMomentumTimeVariation, data.dhg)",
    "coriolis_matrix": "C(q, qd), nv x nv row-major, C qd + g = nle and dM/dt = C + C^T (Pinocchio's "
                       "computeCoriolisMatrix, data.C); row and column i are qd[i]",
    "energy": "J (Pinocchio's kinetic_energy, potential_energy = -sum of m g . c (zero at the root's origin), "
              "mechanical_energy)",
    "restitution_coefficient": "r in [0, 1] (0: plastic, 1: elastic impact); outside it every output is NaN",
    "joint_velocity_after": "velocity just after the impact, in the layout of qd (Pinocchio's data.dq_after)",
    "contact_impulse": "impulses on the robot at the contacts, in their order: [linear (N s); angular (N m s)] of "
                       "a 6d contact, linear of a 3d one, in the contact frame's axes (Pinocchio's data.impulse_c)",
    "solve_status": "status of the constraint solve (policy constraint_solve): 0 solved; cholesky: j + 1 when "
                    "pivot j of the constraint matrix is singular (then nu = 0: the constraints are not enforced); "
                    "svd: how many singular values were cut; damped: 0 unless lambda = 0 and the matrix is singular",
    # n x n row-major matrices, entry [i * n + j] = d output_i / d input_j, i and j joint indices above
    "torque_position_derivative": "dtau/dq, n x n row-major (n = nv), [i*n + j] = d tau_i / d q_j (joint indices above)",
    "torque_velocity_derivative": "dtau/dqd, n x n row-major, [i*n + j] = d tau_i / d qd_j (joint indices above)",
    "inverse_inertia": "M^-1, n x n row-major, [i*n + j] = d qdd_i / d tau_j (joint indices above), symmetric",
    "acceleration_position_derivative": "dqdd/dq, n x n row-major, [i*n + j] = d qdd_i / d q_j (joint indices above)",
    "acceleration_velocity_derivative": "dqdd/dqd, n x n row-major, [i*n + j] = d qdd_i / d qd_j (joint indices above)",
}


# The interface's 6-vectors are Pinocchio's (rules/interface.lp swaps dyn2b's [angular; linear] screws):
# these quantities' inputs and outputs are documented so; UNITS above stay the internal layout (a split
# solver's cache holds internal screws).
IFACE_UNITS = {
    "twist": "[linear (m/s); angular (rad/s)] in the frame's axes, reference point its origin (Pinocchio's "
             "LOCAL velocity, getFrameVelocity)",
    "acceleration": "[linear (m/s^2); angular (rad/s^2)], spatial acceleration in the frame's axes, reference point "
                    "its origin (Pinocchio's LOCAL getFrameAcceleration; gravity not included)",
    "wrench": "[force (N); torque (N m)] in the frame's axes, reference point its origin",
    "twist_root": "[linear (m/s); angular (rad/s)] in root axes, reference point the root's origin (policy "
                  "frame: root; Pinocchio's WORLD velocity)",
    "acceleration_root": "[linear (m/s^2); angular (rad/s^2)], spatial acceleration in root axes, reference point "
                         "the root's origin (policy frame: root; Pinocchio's WORLD acceleration)",
    "wrench_root": "[force (N); torque (N m)] in root axes, reference point the root's origin (policy frame: root)",
    "external_wrench": "[force (N); torque (N m)] exerted on the robot at the frame, in the frame's axes, reference "
                       "point its origin (Pinocchio's pin.Force)",
}
# One line of every header and interface.json: the conventions of the interface.
CONVENTIONS = {
    "six_vectors": "Pinocchio's: motions [linear; angular], forces [force; torque]",
    "frames": "by name, Pinocchio's frame of that name (a link: its BODY frame; a joint: its JOINT or FIXED_JOINT "
              "frame, on the child side; an MJCF site: its OP_FRAME)",
    "constraints": "on the frame's true acceleration (gravity included), in the frame's axes, as Pinocchio's "
                   "RigidConstraintModel: CONTACT_6D the spatial, CONTACT_3D the classical linear acceleration",
}
CONVENTION_LINE = ("Conventions (Pinocchio's): 6-vectors [linear; angular] for motions, [force; torque] for forces; "
                   "frames by name are Pinocchio's frames of that name.")
REFERENCE_OF = {"pose": "root", "twist": "local", "acceleration": "local", "twist_root": "world",
                "acceleration_root": "world"}
# Operators and output quantities in a reference frame (kl:reference): the header says which.
REFERENCED = ("jacobian_column", "jacobian_dot_column", "classical_acceleration", "frame_velocity_derivative",
              "frame_acceleration_derivative")
REFERENCED_QUANTITIES = ("jacobian", "jacobian_dot", "classical_acceleration") + tuple(FRAME_DERIVATIVES)

REFERENCE_DOC = {
    "world": "reference WORLD: root axes, velocity of the point at the root's origin",
    "local": "reference LOCAL: the frame's own axes, velocity of its origin",
    "local_world_aligned": "reference LOCAL_WORLD_ALIGNED: root axes, velocity of the frame's origin",
}
# A free flyer's slices (Pinocchio's JointModelFreeFlyer), appended to the units above when there is one.
FREE_UNITS = {
    "joint_position": "; a free flyer: [x, y, z (m), qx, qy, qz, qw] (position, then quaternion)",
    "joint_velocity": "; a free flyer: [linear (m/s); angular (rad/s)] in its child frame",
    "joint_acceleration": "; a free flyer: [linear (m/s^2); angular (rad/s^2)] in its child frame",
    "joint_force": "; a free flyer: [force (N); torque (N m)] in its child frame",
}
# A continuous joint's slice of q (Pinocchio's JointModelRevoluteUnbounded), appended like FREE_UNITS.
CONTINUOUS_UNITS = {"joint_position": "; a continuous joint: [cos theta, sin theta] of its angle theta"}
CONTINUOUS_DOC = [
    "A continuous joint (unbounded revolute, URDF type continuous) has Pinocchio's",
    "JointModelRevoluteUnbounded layout: its slice of q is [cos theta, sin theta] of its angle theta (nq = 2),",
    "its slices of qd, qdd and tau one entry each (nv = 1). The pair (c, s) is used as given, as Pinocchio does:",
    "the joint's rotation is c I + s [axis]x + (1 - c) axis axis^T, not normalised. Off the unit circle that is",
    "no rotation: the kinematics, rnea, aba, nle and gravity still equal Pinocchio's, the mass matrix, its",
    "inverse, the derivatives and LOCAL Jacobians need a unit pair. Derivatives with respect to q are with",
    "respect to the tangent, theta (Pinocchio's convention): one column per entry of qd.",
]
# A spherical joint's slices (Pinocchio's JointModelSpherical), appended like FREE_UNITS.
SPHERICAL_UNITS = {
    "joint_position": "; a spherical joint: [qx, qy, qz, qw] (unit quaternion)",
    "joint_velocity": "; a spherical joint: angular (rad/s) in its child frame",
    "joint_acceleration": "; a spherical joint: angular (rad/s^2) in its child frame",
    "joint_force": "; a spherical joint: torque (N m) in its child frame",
}
SPHERICAL_DOC = [
    "A spherical (ball) joint has Pinocchio's JointModelSpherical layout: its slice of q is the",
    "orientation of its child frame in its parent frame as a quaternion [qx, qy, qz, qw] (scalar last;",
    "the origins coincide), its slices of qd and qdd the angular velocity (acceleration) of the child",
    "relative to the parent in child-frame axes, its slice of tau the torque on the child in child-frame",
    "axes. A quaternion that is not of unit length is normalised; a zero quaternion gives NaN.",
]
MIMIC_DOC = [
    "A mimic joint (URDF <mimic>, read as Pinocchio's mimic=True) has no slice of q, qd, qdd or tau: it",
    "moves as q = k q_leader + offset (qd, qdd scaled by k), and k times its own joint torque is added to",
    "its leader's, as in Pinocchio's JointModelMimic (nq = nv = 0).",
]

FREE_DOC = [
    "A free flyer (a floating base) has Pinocchio's JointModelFreeFlyer layout, so vectors pass between",
    "the two unchanged: its slice of q is [x, y, z, qx, qy, qz, qw], the position (m) of its child frame",
    "in its parent frame and the orientation as a quaternion, scalar last; its slices of qd and qdd are",
    "[linear; angular] velocity (acceleration) of the child frame relative to the parent, in child-frame",
    "axes; its slice of tau is the wrench [force; torque] on the child, in child-frame axes. A quaternion",
    "that is not of unit length is normalised (R is that of q/|q|); a zero quaternion gives NaN.",
]

# With a free flyer, the derivative matrices follow Pinocchio's tangent-space convention.
FREE_DERIVATIVE_DOC = [
    "Derivatives with a free flyer (Pinocchio's convention, computeRNEADerivatives/computeABADerivatives):",
    "with respect to the tangent space, q integrated by v. The free flyer's six columns of a d/dq matrix",
    "are d/dx at x = 0 of the configuration q (+) x, whose base pose is the pose of q times exp(x), x =",
    "[linear; angular] in the base frame (pin.integrate); so every matrix is nv x nv (n = nv), also d/dq.",
]
