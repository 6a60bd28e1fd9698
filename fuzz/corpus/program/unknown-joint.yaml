program: p
steps:
  - ptp: {joint_z: 1, tool0_joint: 0}
