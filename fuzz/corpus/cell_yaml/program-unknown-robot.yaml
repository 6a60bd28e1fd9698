cell: c
robots:
  - {name: r, urdf: r.urdf}
  - {name: s, urdf: s.urdf}
programs:
  - {name: p, file: p.yaml}
  - {name: q, file: q.csv, robot: zz}
clamps:
  - {name: k, robot: zz, link: l, model: m}
