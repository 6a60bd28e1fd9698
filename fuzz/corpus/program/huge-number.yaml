program: p
steps:
  - ptp: {joint_a6: 1e308}
  - ptp: {joint_a6: -1e308}
  - wait: 1e-320
