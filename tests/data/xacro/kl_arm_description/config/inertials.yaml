# Solid cylinders along each link's z axis (the macros turn them into inertia tensors).
links:
  base: {mass: 3.42, radius: 0.075, length: 0.11}
  shoulder: {mass: 1.97, radius: 0.062, length: 0.14}
  upper_arm: {mass: 1.61, radius: 0.048, length: 0.31}
  forearm: {mass: 1.13, radius: 0.041, length: 0.27}
  wrist: {mass: 0.57, radius: 0.036, length: 0.09}
tool:
  mass: 0.31
  size: [0.04, 0.06, 0.05]
