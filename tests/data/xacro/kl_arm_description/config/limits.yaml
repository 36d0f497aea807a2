shoulder_joint: {lower: !degrees -175, upper: !degrees 175, effort: 39.0, velocity: !degrees 110}
upper_arm_joint: {lower: !degrees -128, upper: !degrees 128, effort: 39.0, velocity: !degrees 110}
forearm_joint: {lower: !degrees -147.8, upper: !degrees 147.8, effort: 21.0, velocity: !degrees 140}
wrist_joint: {lower: !radians -pi, upper: !radians pi, effort: 9.0, velocity: !degrees 170}
tool_joint: {lower: 0.0, upper: 0.04, effort: 25.0, velocity: 0.1}
