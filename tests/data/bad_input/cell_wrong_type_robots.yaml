cell: wrong_types
robots: robot_one_joint.urdf
