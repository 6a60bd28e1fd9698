# The embedded demo cell: HarnessTwin's own six-axis robot (assets/robots/ht_r6) with a static dress
# pack along the upper arm, a dynamic pack across the elbow (A3) with visible slack, a branched pack
# from the forearm to the wrist and the upper arm, a fixture table and a safety fence within reach,
# three scanner stations with 2 mm range noise. `twin synth` scans it; the result feeds `twin build`.
cell: demo
description: ht_r6 spot-welding cell with three dress packs
seed: 42
safety_margin_m: 0.05

robots:
  - name: r1
    urdf: ../../assets/robots/ht_r6/ht_r6.urdf
    base: {xyz: [0.12, -0.08, 0.0], rpy_deg: [0, 0, 9]}   # rough: what an engineer reads off the CAD layout

truth:
  r1:
    base: {xyz: [0, 0, 0], rpy_deg: [0, 0, 0]}
    joints_deg: {joint_a1: 20, joint_a2: -25, joint_a3: 20, joint_a4: 35, joint_a5: -40, joint_a6: 60}

clamps:
  - {name: c1, robot: r1, link: link_2, model: ring_clamp_50,   pose: {xyz: [-0.209, -0.23, 0.95], rpy_deg: [0, -90, 0]}}
  - {name: c2, robot: r1, link: link_3, model: ring_clamp_50,   pose: {xyz: [0.30, 0.0, 0.285], rpy_deg: [0, 8.9, 0]}}
  - {name: c3, robot: r1, link: link_3, model: saddle_clamp_32, pose: {xyz: [-0.20, -0.208, 0.0], rpy_deg: [90, 0, 0]}}
  - {name: c4, robot: r1, link: link_4, model: saddle_clamp_32, pose: {xyz: [0.60, -0.188, 0.0], rpy_deg: [90, 0, 0]}}
  - {name: c5, robot: r1, link: link_2, model: saddle_clamp_32, pose: {xyz: [-0.211, -0.30, 0.55], rpy_deg: [0, -90, 0]}}

harnesses:
  - name: upper_arm_pack
    kind: static
    robot: r1
    link: link_2
    radius_m: 0.025
    route: [[0.0, -0.37, 0.25], [-0.02, -0.37, 0.65], [-0.04, -0.37, 1.05]]
  - name: elbow_loop
    kind: dynamic
    from: c1
    to: c2
    length_m: 1.1
    radius_m: 0.025
  - name: forearm_tree
    kind: dynamic
    from: c3
    to: c4
    length_m: 1.6
    radius_m: 0.016
    branches: [{at: 0.45, to: c5, length_m: 1.0, radius_m: 0.012}]

environment:
  - {name: floor, box: {size: [9, 9, 0.02]}, pose: {xyz: [0.5, 0, -0.01]}, material: {color: [95, 95, 100], reflectance: 0.3}}
  - {name: fixture_table, table: {size: [1.2, 0.8], height: 0.85}, pose: {xyz: [2.1, 0.6, 0], rpy_deg: [0, 0, 15]}}
  - {name: fixture_part, box: {size: [0.6, 0.35, 0.25]}, pose: {xyz: [2.1, 0.6, 0.975], rpy_deg: [0, 0, 15]}, material: {color: [170, 175, 180], reflectance: 0.7}}
  - {name: fence_south, fence: {from: [-2.0, -2.3], to: [3.8, -2.3], height: 2.0}}
  - {name: fence_east, fence: {from: [3.8, -2.3], to: [3.8, 2.8], height: 2.0}}
  - {name: pillar, box: {size: [0.4, 0.4, 3.5]}, pose: {xyz: [-1.6, 2.2, 1.75]}, material: {color: [200, 200, 195], reflectance: 0.5}}

scanner_stations:
  - {name: s1, pose: {xyz: [3.3, -1.8, 1.6]}, look_at: [0.6, 0.0, 1.2], azimuth_deg: [-45, 45], elevation_deg: [-40, 35], step_deg: 0.07}
  - {name: s2, pose: {xyz: [-2.2, -1.2, 2.1]}, look_at: [0.4, 0.0, 1.1], azimuth_deg: [-45, 45], elevation_deg: [-45, 30], step_deg: 0.07}
  - {name: s3, pose: {xyz: [1.2, 3.0, 1.8]}, look_at: [0.5, 0.0, 1.2], azimuth_deg: [-45, 45], elevation_deg: [-45, 30], step_deg: 0.07}

noise: {range_sigma_base_mm: 0.5, range_sigma_per_m_mm: 0.3, mixed_pixel_probability: 0.2, surface_irregularity_mm: 2}

programs:
  - {name: weld_fixture, robot: r1, file: programs/weld_fixture.yaml}
