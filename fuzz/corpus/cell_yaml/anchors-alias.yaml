cell: &a c
robots:
  - &r {name: r, urdf: r.urdf}
  - *r
  - <<: *r
    name: s
