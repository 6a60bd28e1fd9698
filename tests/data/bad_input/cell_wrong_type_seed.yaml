cell: wrong_types
seed: forty-two
robots:
  - name: r1
    urdf: robot_one_joint.urdf
