program: p
program: q
steps:
  - ptp: {joint_a1: 1, joint_a1: 2}
