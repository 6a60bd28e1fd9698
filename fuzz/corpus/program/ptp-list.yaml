program: p
steps:
  - ptp: [1, 2, 3, 4, 5, 6]
  - ptp: joint_a1
