program: p
steps:
  - ptp: {joint_a1: 999, joint_a2: -1e308}
