cell: c
robots:
  - {name: r, urdf: r.urdf}
environment:
  - {type: box, size: [1, 2, 3]}
harnesses: ~
