# Frame of each joint in its parent link: xyz in metres, rpy with units (xacro's !degrees / !radians tags).
base_to_shoulder:
  xyz: [0.0, 0.0, 0.1283]
  rpy: [0.0, 0.0, 0.0]
shoulder_to_upper_arm:
  xyz: [0.0, 0.0462, 0.0916]
  rpy: [!degrees 90, 0.0, !degrees -7.5]
upper_arm_to_forearm:
  xyz: [0.3105, 0.0, -0.0184]
  rpy: [0.0, 0.0, !radians pi/12]
forearm_to_wrist:
  xyz: [0.2714, 0.0095, 0.0]
  rpy: [!degrees -90, 0.0, 0.0]
