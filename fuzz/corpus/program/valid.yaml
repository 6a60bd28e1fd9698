program: weld_seam_1
robot: r1
description: seam 1, left
velocity: 1.0
acceleration: 0.5
start_deg: {joint_a1: 0, joint_a2: -90}
steps:
  - ptp: {joint_a1: 30, joint_a2: -60, joint_a6: 720}
    velocity: 0.5
    acceleration: 0.3
    label: approach
  - wait: 1.5
    label: dwell
  - ptp: {joint_a3: 90, joint_a4: -340, joint_a5: 0}
