cell: c
colour: red
robots:
  - {name: r, urdf: r.urdf}
