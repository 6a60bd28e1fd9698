cell: c
cell: d
robots:
  - {name: r, urdf: r.urdf}
