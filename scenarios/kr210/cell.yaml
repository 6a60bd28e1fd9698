# KUKA KR 210 L150 (real model, ../shared/assets) with a static pack on the upper arm and a dynamic
# pack across the elbow; two stations, 2 mm noise. For tests; the robot is read from ../shared.
cell: kr210
seed: 11
robots:
  - name: r1
    urdf: ../../../shared/assets/robots/kuka_kr210l150/kuka_kr210l150.urdf
    base: {xyz: [-0.15, 0.1, 0], rpy_deg: [0, 0, -12]}
truth:
  r1:
    base: {xyz: [0, 0, 0], rpy_deg: [0, 0, 0]}
    joints_deg: {joint_a1: -15, joint_a2: -20, joint_a3: 25, joint_a4: -30, joint_a5: 45, joint_a6: 20}
clamps:
  - {name: k1, robot: r1, link: link_2, model: ring_clamp_50, pose: {xyz: [-0.245, -0.2, 1.0], rpy_deg: [0, -90, 0]}}
  - {name: k2, robot: r1, link: link_3, model: ring_clamp_50, pose: {xyz: [0.5, 0.2, 0.191], rpy_deg: [0, 7.4, 0]}}
harnesses:
  - {name: arm_pack, kind: static, robot: r1, link: link_2, radius_m: 0.03, route: [[0.0, -0.44, 0.3], [0.0, -0.44, 0.8], [0.0, -0.44, 1.2]]}
  - {name: elbow_pack, kind: dynamic, from: k1, to: k2, length_m: 1.4, radius_m: 0.025}
environment:
  - {name: floor, box: {size: [8, 8, 0.02]}, pose: {xyz: [0.5, 0, -0.01]}}
  - {name: fixture, table: {size: [1.0, 0.8], height: 0.9}, pose: {xyz: [2.3, -0.8, 0]}}
scanner_stations:
  - {name: s1, pose: {xyz: [3.5, -2.5, 1.7]}, look_at: [0.6, 0, 1.3], azimuth_deg: [-40, 40], elevation_deg: [-35, 35], step_deg: 0.12}
  - {name: s2, pose: {xyz: [-2.5, -2.0, 2.2]}, look_at: [0.4, 0, 1.2], azimuth_deg: [-40, 40], elevation_deg: [-40, 30], step_deg: 0.12}
noise: {range_sigma_base_mm: 0.5, range_sigma_per_m_mm: 0.3}
