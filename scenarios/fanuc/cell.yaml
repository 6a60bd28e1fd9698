# FANUC M-10iA (real model, ../shared/assets) with a static pack on the upper arm and a dynamic pack
# from the back of the upper arm over the elbow to the top of the forearm; two stations, 2 mm noise.
# For tests and the figures of a robot no stage was tuned on; the robot is read from ../shared.
cell: fanuc
seed: 15
robots:
  - name: r1
    urdf: ../../../shared/assets/robots/fanuc_m10ia/fanuc_m10ia.urdf
    base: {xyz: [0.2, -0.15, 0], rpy_deg: [0, 0, 20]}
truth:
  r1:
    base: {xyz: [0, 0, 0], rpy_deg: [0, 0, 0]}
    joints_deg: {joint_1: 25, joint_2: 15, joint_3: -10, joint_4: 40, joint_5: -45, joint_6: 70}
clamps:
  - {name: k1, robot: r1, link: link_2, model: ring_clamp_50, pose: {xyz: [-0.148, -0.13, 0.45], rpy_deg: [0, -90, 0]}}
  - {name: k2, robot: r1, link: link_4, model: ring_clamp_50, pose: {xyz: [0.32, -0.03, 0.116], rpy_deg: [0, 0, 0]}}
harnesses:
  - {name: arm_pack, kind: static, robot: r1, link: link_2, radius_m: 0.02, route: [[0.0, -0.26, 0.08], [0.0, -0.26, 0.3], [0.0, -0.26, 0.5]]}
  - {name: elbow_pack, kind: dynamic, from: k1, to: k2, length_m: 0.95, radius_m: 0.025}
environment:
  - {name: floor, box: {size: [6, 6, 0.02]}, pose: {xyz: [0.3, 0, -0.01]}}
  - {name: fixture, table: {size: [0.8, 0.6], height: 0.8}, pose: {xyz: [1.6, -0.7, 0]}}
scanner_stations:
  - {name: s1, pose: {xyz: [2.6, -1.9, 1.6]}, look_at: [0.3, 0, 0.8], azimuth_deg: [-40, 40], elevation_deg: [-35, 35], step_deg: 0.1}
  - {name: s2, pose: {xyz: [-1.9, -1.7, 1.9]}, look_at: [0.2, 0, 0.8], azimuth_deg: [-40, 40], elevation_deg: [-40, 30], step_deg: 0.1}
noise: {range_sigma_base_mm: 1.0, range_sigma_per_m_mm: 0.3}
