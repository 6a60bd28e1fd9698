program: p
steps:
  - ptp: {joint_a1: 1}
    wait: 2
  - {}
  - label: x
  - 5
