cell: demo
description: two robots, one seam
seed: 42
safety_margin_m: 0.05
scans: [scans/station_1.ptx, scans/b.ply]
crop: {min: [-3, -3, -0.1], max: [3, 3, 3]}
robots:
  - name: r1
    urdf: ../robots/r1.urdf
    base: {xyz: [0, 0, 0], rpy_deg: [0, 0, 90]}
    joint_guess_deg: {joint_a1: 0, joint_a2: -90}
  - name: r2
    urdf: /abs/r2.urdf
clamps:
  - name: c1
    robot: r1
    link: link_3
    model: ring_clamp_50
    pose: {xyz: [0.1, 0, 0.05], rpy_deg: [0, 90, 0]}
  - name: c2
    robot: r2
    link: link_1
    model: clamps/custom.yaml
programs:
  - name: p1
    file: programs/p1.yaml
    robot: r1
  - name: p2
    file: programs/p2.csv
    robot: r2
stages:
  fit: {max_iterations: 50}
  segmentation: {link_distance: 0.03, list: [1, 2, 3]}
