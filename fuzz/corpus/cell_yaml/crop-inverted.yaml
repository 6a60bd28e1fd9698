cell: c
crop: {min: [1, 1, 1], max: [0, 0, 0]}
robots:
  - {name: r, urdf: r.urdf}
