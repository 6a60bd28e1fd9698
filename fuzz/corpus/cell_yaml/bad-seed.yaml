cell: c
seed: -1
safety_margin_m: -0.5
robots:
  - {name: r, urdf: r.urdf}
