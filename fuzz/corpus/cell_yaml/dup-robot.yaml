cell: c
robots:
  - {name: r, urdf: r.urdf}
  - {name: r, urdf: s.urdf}
programs:
  - {name: p, file: p.txt}
