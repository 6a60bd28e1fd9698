program: nan_target
steps:
  - ptp: {j1: .nan}
