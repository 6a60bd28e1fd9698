cell: c
robots:
  - {name: r, urdf: r.urdf}
stages:
  fit: {a: {b: c}}
  seg: 3
