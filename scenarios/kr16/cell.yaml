# KUKA KR 16-2 (real model, ../shared/assets): a static pack along the arm, one station close by,
# 1 mm noise, no mixed pixels. For tests.
cell: kr16
seed: 12
robots:
  - name: r1
    urdf: ../../../shared/assets/robots/kuka_kr16_2/kuka_kr16_2.urdf
    base: {xyz: [0.2, 0.0, 0.4], rpy_deg: [0, 0, 20]}   # rough: the pedestal height known to 0.1 m
truth:
  r1:
    base: {xyz: [0, 0, 0.5], rpy_deg: [0, 0, 0]}
    joints_deg: {joint_a1: 30, joint_a2: -40, joint_a3: 20, joint_a4: 40, joint_a5: 30, joint_a6: -50}
harnesses:
  - {name: arm_pack, kind: static, robot: r1, link: link_2, radius_m: 0.02, route: [[0.1, -0.3, 0.0], [0.4, -0.3, 0.02], [0.7, -0.3, 0.0]]}
  - {name: forearm_pack, kind: static, robot: r1, link: link_3, radius_m: 0.015, route: [[-0.2, -0.14, 0.0], [0.1, -0.14, 0.0], [0.35, -0.14, 0.0]]}
environment:
  - {name: floor, box: {size: [6, 6, 0.02]}, pose: {xyz: [0, 0, -0.01]}}
  - {name: pedestal, box: {size: [0.7, 0.7, 0.5]}, pose: {xyz: [0, 0, 0.25]}, material: {color: [120, 120, 125], reflectance: 0.4}}
scanner_stations:
  - {name: s1, pose: {xyz: [2.2, -1.6, 1.5]}, look_at: [0.4, 0, 1.0], azimuth_deg: [-40, 40], elevation_deg: [-40, 35], step_deg: 0.1}
noise: {range_sigma_base_mm: 0.5, range_sigma_per_m_mm: 0.15, mixed_pixel_probability: 0}
