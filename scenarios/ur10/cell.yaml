# Universal Robots UR10 (real model, ../shared/assets) with thin packs on the upper arm and the
# forearm; two stations, 3 mm noise and angular jitter. For tests.
cell: ur10
seed: 13
robots:
  - name: r1
    urdf: ../../../shared/assets/robots/ur10/ur10.urdf
    base: {xyz: [0.05, -0.1, 0.8], rpy_deg: [0, 0, 10]}
truth:
  r1:
    base: {xyz: [0, 0, 0.8], rpy_deg: [0, 0, 0]}
    joints_deg: {shoulder_pan_joint: 20, shoulder_lift_joint: -70, elbow_joint: 80, wrist_1_joint: -90, wrist_2_joint: -90, wrist_3_joint: 30}
harnesses:
  - {name: upper_arm_pack, kind: static, robot: r1, link: upper_arm_link, radius_m: 0.015, route: [[-0.1, 0.09, 0.176], [-0.35, 0.09, 0.176], [-0.6, 0.09, 0.176]]}
  - {name: forearm_pack, kind: static, robot: r1, link: forearm_link, radius_m: 0.012, route: [[-0.05, 0.07, 0.05], [-0.3, 0.07, 0.05], [-0.55, 0.07, 0.05]]}
environment:
  - {name: floor, box: {size: [6, 6, 0.02]}, pose: {xyz: [0, 0, -0.01]}}
  - {name: bench, table: {size: [1.2, 0.9], height: 0.8}, pose: {xyz: [0, 0, 0]}}
scanner_stations:
  - {name: s1, pose: {xyz: [2.0, -1.5, 1.6]}, look_at: [0.2, 0, 1.2], azimuth_deg: [-40, 40], elevation_deg: [-40, 35], step_deg: 0.1}
  - {name: s2, pose: {xyz: [-1.5, 1.8, 1.9]}, look_at: [0.2, 0, 1.2], azimuth_deg: [-40, 40], elevation_deg: [-40, 35], step_deg: 0.1}
noise: {range_sigma_base_mm: 1.0, range_sigma_per_m_mm: 0.8, angular_jitter_deg: 0.002}
