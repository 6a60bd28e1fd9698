program: p
steps:
  - wait: 1
