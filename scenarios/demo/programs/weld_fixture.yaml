# Taught against the CAD: from the scan pose over the fixture, down to the first weld spot (the
# forearm and its dress packs come close to the fixture part), two more spots, back home.
program: weld_fixture
robot: r1
velocity: 0.6
acceleration: 0.5
start_deg: {joint_a1: 20, joint_a2: -25, joint_a3: 20, joint_a4: 35, joint_a5: -40, joint_a6: 60}
steps:
  - ptp: {joint_a1: 22, joint_a2: 10, joint_a3: 5, joint_a4: 10, joint_a5: 60, joint_a6: 30}
    label: over_fixture
  - ptp: {joint_a2: 22, joint_a3: 12, joint_a5: 65}
    velocity: 0.2
    label: spot_1
  - wait: 0.8
  - ptp: {joint_a1: 12, joint_a2: 24, joint_a3: 10}
    velocity: 0.2
    label: spot_2
  - wait: 0.8
  - ptp: {joint_a1: 6, joint_a2: 20, joint_a3: 16, joint_a5: 58}
    velocity: 0.2
    label: spot_3
  - wait: 0.8
  - ptp: {joint_a1: 0, joint_a2: -30, joint_a3: 30, joint_a4: 0, joint_a5: -30, joint_a6: 0}
    label: home
