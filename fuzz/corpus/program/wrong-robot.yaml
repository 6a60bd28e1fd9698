program: p
robot: r2
steps:
  - wait: 0
