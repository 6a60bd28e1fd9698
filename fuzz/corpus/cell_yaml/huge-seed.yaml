cell: c
seed: 99999999999999999999999
robots:
  - {name: r, urdf: r.urdf}
