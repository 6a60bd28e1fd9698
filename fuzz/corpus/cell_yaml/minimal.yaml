cell: c
robots:
  - name: r
    urdf: r.urdf
