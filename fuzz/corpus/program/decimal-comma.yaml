program: p
steps:
  - ptp: {joint_a1: 1,5}
    velocity: 0,5
