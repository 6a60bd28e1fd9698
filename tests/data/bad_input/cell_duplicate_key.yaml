cell: duplicate
robots:
  - name: r1
    urdf: robot_one_joint.urdf
    urdf: other.urdf
