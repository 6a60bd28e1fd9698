program: unknown_joint
steps:
  - ptp: {j1: 10}
  - ptp: {j7: 10}
