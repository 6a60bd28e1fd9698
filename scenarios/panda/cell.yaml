# Franka Emika Panda (real model, ../shared/assets; its *_sc capsules are collision-only and not
# scanned) with a thin cable along link 5; one close station, 1 mm noise. For tests.
cell: panda
seed: 14
robots:
  - name: r1
    urdf: ../../../shared/assets/robots/franka_panda/franka_panda.urdf
    base: {xyz: [0.03, 0.02, 0.75], rpy_deg: [0, 0, 5]}
truth:
  r1:
    base: {xyz: [0, 0, 0.75], rpy_deg: [0, 0, 0]}
    joints_deg: {panda_joint1: 10, panda_joint2: -30, panda_joint3: 0, panda_joint4: -120, panda_joint5: 10, panda_joint6: 100, panda_joint7: 45}
harnesses:
  - {name: link5_cable, kind: static, robot: r1, link: panda_link5, radius_m: 0.008, route: [[0.0, 0.07, -0.22], [0.0, 0.075, -0.12], [0.0, 0.07, -0.04]]}
environment:
  - {name: floor, box: {size: [5, 5, 0.02]}, pose: {xyz: [0, 0, -0.01]}}
  - {name: table, table: {size: [1.0, 0.8], height: 0.75}, pose: {xyz: [0.2, 0, 0]}}
scanner_stations:
  - {name: s1, pose: {xyz: [1.6, -1.1, 1.5]}, look_at: [0.2, 0, 1.1], azimuth_deg: [-35, 35], elevation_deg: [-40, 30], step_deg: 0.08}
noise: {range_sigma_base_mm: 0.5, range_sigma_per_m_mm: 0.2}
