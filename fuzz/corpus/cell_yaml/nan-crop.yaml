cell: c
crop: {min: [.nan, 0, 0], max: [.inf, -.inf, 1e999]}
robots:
  - {name: r, urdf: r.urdf}
