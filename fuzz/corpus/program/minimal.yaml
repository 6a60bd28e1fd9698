program: p
steps:
  - ptp: {joint_a1: 10}
