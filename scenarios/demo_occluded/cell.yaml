# The demo robot seen from one station behind a second fence panel and the pillar (heavy
# occlusion), 5 mm noise, thicker packs (radius 40 mm). For tests of robustness.
cell: demo_occluded
seed: 15
robots:
  - name: r1
    urdf: ../../assets/robots/ht_r6/ht_r6.urdf
    base: {xyz: [0.2, 0.1, 0], rpy_deg: [0, 0, -20]}
truth:
  r1:
    joints_deg: {joint_a1: -30, joint_a2: 10, joint_a3: -10, joint_a4: -60, joint_a5: 50, joint_a6: -90}
clamps:
  - {name: c1, robot: r1, link: link_2, model: ring_clamp_50, pose: {xyz: [-0.209, -0.23, 0.95], rpy_deg: [0, -90, 0]}}
  - {name: c2, robot: r1, link: link_3, model: ring_clamp_50, pose: {xyz: [0.30, 0.0, 0.285], rpy_deg: [0, 8.9, 0]}}
harnesses:
  - {name: upper_arm_pack, kind: static, robot: r1, link: link_2, radius_m: 0.04, route: [[0.0, -0.38, 0.25], [-0.03, -0.38, 0.7], [-0.05, -0.38, 1.05]]}
  - {name: elbow_loop, kind: dynamic, from: c1, to: c2, length_m: 1.2, radius_m: 0.024}
environment:
  - {name: floor, box: {size: [9, 9, 0.02]}, pose: {xyz: [0.5, 0, -0.01]}}
  - {name: fence, fence: {from: [1.5, -2.5], to: [3.5, -0.5], height: 1.8, mesh_pitch: 0.04}}
  - {name: pillar, box: {size: [0.35, 0.35, 3.0]}, pose: {xyz: [2.1, -0.35, 1.5]}}
scanner_stations:
  - {name: s1, pose: {xyz: [3.4, -2.4, 1.7]}, look_at: [0.5, 0, 1.3], azimuth_deg: [-40, 40], elevation_deg: [-40, 35], step_deg: 0.1}
noise: {range_sigma_base_mm: 1.0, range_sigma_per_m_mm: 0.8, mixed_pixel_probability: 0.4, surface_irregularity_mm: 3}
