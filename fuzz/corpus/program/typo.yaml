program: p
stesp:
  - wait: 1
