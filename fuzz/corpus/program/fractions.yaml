program: p
steps:
  - ptp: {joint_a1: 1}
    velocity: 0
    acceleration: 1.0000001
  - wait: 86401
  - wait: -1
