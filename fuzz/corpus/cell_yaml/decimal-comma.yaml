cell: c
safety_margin_m: 0,05
robots:
  - name: r
    urdf: r.urdf
    base: {xyz: [0,5, 0, 0], rpy_deg: [0, 0]}
    joint_guess_deg: {a1: 1,5}
