program: p
velocity: .nan
steps:
  - ptp: {joint_a1: .nan}
  - wait: .inf
