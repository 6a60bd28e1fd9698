# A virtual assembly board (cable-description-before-after, Sec. 3 and Fig. 2): connector receptors,
# cable holders, a printed layout drawing, and two cables routed through the holders - blue
# (1.30 mm radius) and green (1.15 mm), the green one laid second and crossing over the blue one.
# A close-range stereo depth camera (D405-like: depth noise growing with depth squared) captures the
# board from 13 positions equally spaced between its left and right ends, before and after the
# cables are laid, with a small change of the camera path in between. `twin synth` writes
# before.ply, after.ply and truth/cables.json; `twin cables` finds the cables again.
cell: board
description: assembly board, two cables crossing, 13 camera positions before and after
seed: 11

robots:   # the robot that carries the camera; it stands behind the board, out of every view
  - name: r1
    urdf: ../../assets/robots/ht_r6/ht_r6.urdf
    base: {xyz: [0, 1.0, -0.75]}   # on the floor, 0.75 m below the table top

scanner:
  kind: stereo_depth
  image: [424, 240]
  horizontal_fov_deg: 87
  depth_range_m: [0.07, 0.5]
  baseline_mm: 18
  disparity_sigma_px: 0.08
  native_width: 1280
  flying_pixel_probability: 0.1
  color_sigma: 2
  ambient: 0.6
  pose_change: {xyz: [0.003, -0.002, 0.001], rpy_deg: [0.3, -0.2, 0.6]}

environment:
  - {name: table, box: {size: [1.0, 0.7, 0.02]}, pose: {xyz: [0, 0, -0.01]}, material: {color: [120, 120, 125]}}
  - {name: board, box: {size: [0.70, 0.32, 0.02]}, pose: {xyz: [0, 0, 0.01]}, material: {color: [225, 215, 185]}}
  # printed layout drawing (0.2 mm thick ink)
  - {name: border_south, box: {size: [0.64, 0.003, 0.0002]}, pose: {xyz: [0, -0.14, 0.0201]}, material: {color: [60, 60, 60]}}
  - {name: border_north, box: {size: [0.64, 0.003, 0.0002]}, pose: {xyz: [0, 0.14, 0.0201]}, material: {color: [60, 60, 60]}}
  - {name: border_west, box: {size: [0.003, 0.28, 0.0002]}, pose: {xyz: [-0.32, 0, 0.0201]}, material: {color: [60, 60, 60]}}
  - {name: border_east, box: {size: [0.003, 0.28, 0.0002]}, pose: {xyz: [0.32, 0, 0.0201]}, material: {color: [60, 60, 60]}}
  - {name: title_block, box: {size: [0.06, 0.025, 0.0002]}, pose: {xyz: [0.26, -0.115, 0.0201]}, material: {color: [30, 30, 30]}}
  - {name: label_w, box: {size: [0.03, 0.012, 0.0002]}, pose: {xyz: [-0.27, 0.105, 0.0201]}, material: {color: [30, 30, 30]}}
  - {name: label_n, box: {size: [0.05, 0.01, 0.0002]}, pose: {xyz: [-0.02, 0.12, 0.0201], rpy_deg: [0, 0, 8]}, material: {color: [40, 40, 40]}}
  - {name: label_s, box: {size: [0.04, 0.012, 0.0002]}, pose: {xyz: [0.05, -0.115, 0.0201], rpy_deg: [0, 0, -12]}, material: {color: [40, 40, 40]}}
  - {name: axis_a, box: {size: [0.002, 0.2, 0.0002]}, pose: {xyz: [-0.17, 0, 0.0201], rpy_deg: [0, 0, 20]}, material: {color: [90, 90, 90]}}
  - {name: axis_b, box: {size: [0.002, 0.2, 0.0002]}, pose: {xyz: [0.23, 0.01, 0.0201], rpy_deg: [0, 0, -25]}, material: {color: [90, 90, 90]}}
  - {name: patch_ne, box: {size: [0.02, 0.02, 0.0002]}, pose: {xyz: [0.22, 0.11, 0.0201], rpy_deg: [0, 0, 30]}, material: {color: [150, 90, 40]}}
  - {name: patch_sw, box: {size: [0.025, 0.015, 0.0002]}, pose: {xyz: [-0.22, -0.11, 0.0201], rpy_deg: [0, 0, -15]}, material: {color: [150, 90, 40]}}
  # printed fields and labels of the layout drawing inside the cameras' view: texture at 1-6 cm
  - {name: field_a, box: {size: [0.07, 0.045, 0.0002]}, pose: {xyz: [-0.17, 0.0, 0.0201], rpy_deg: [0, 0, 5]}, material: {color: [185, 180, 160]}}
  - {name: field_b, box: {size: [0.06, 0.05, 0.0002]}, pose: {xyz: [0.06, 0.02, 0.0201], rpy_deg: [0, 0, -10]}, material: {color: [190, 185, 150]}}
  - {name: field_c, box: {size: [0.08, 0.035, 0.0002]}, pose: {xyz: [0.21, -0.045, 0.0201], rpy_deg: [0, 0, 15]}, material: {color: [180, 175, 160]}}
  - {name: field_d, box: {size: [0.05, 0.05, 0.0002]}, pose: {xyz: [-0.06, -0.085, 0.0201], rpy_deg: [0, 0, 35]}, material: {color: [185, 180, 155]}}
  - {name: text_1, box: {size: [0.025, 0.008, 0.0002]}, pose: {xyz: [-0.13, 0.09, 0.0202], rpy_deg: [0, 0, -5]}, material: {color: [35, 35, 35]}}
  - {name: text_2, box: {size: [0.018, 0.008, 0.0002]}, pose: {xyz: [0.02, -0.06, 0.0202], rpy_deg: [0, 0, 60]}, material: {color: [35, 35, 35]}}
  - {name: text_3, box: {size: [0.03, 0.01, 0.0002]}, pose: {xyz: [0.15, 0.03, 0.0202], rpy_deg: [0, 0, -30]}, material: {color: [35, 35, 35]}}
  - {name: text_4, box: {size: [0.02, 0.012, 0.0002]}, pose: {xyz: [-0.22, -0.03, 0.0202], rpy_deg: [0, 0, 20]}, material: {color: [35, 35, 35]}}
  - {name: text_5, box: {size: [0.022, 0.009, 0.0002]}, pose: {xyz: [0.09, 0.105, 0.0202], rpy_deg: [0, 0, 10]}, material: {color: [35, 35, 35]}}
  - {name: text_6, box: {size: [0.016, 0.016, 0.0002]}, pose: {xyz: [-0.03, 0.06, 0.0202], rpy_deg: [0, 0, 45]}, material: {color: [50, 50, 50]}}
  - {name: dim_line_1, box: {size: [0.12, 0.002, 0.0002]}, pose: {xyz: [0.0, -0.095, 0.0202], rpy_deg: [0, 0, 3]}, material: {color: [70, 70, 70]}}
  - {name: dim_line_2, box: {size: [0.002, 0.09, 0.0002]}, pose: {xyz: [0.185, 0.035, 0.0202], rpy_deg: [0, 0, -8]}, material: {color: [70, 70, 70]}}
  # connector receptors (white) behind the connector positions
  - {name: receptor_bl, box: {size: [0.018, 0.016, 0.012]}, pose: {xyz: [-0.223, 0.06, 0.026]}, material: {color: [235, 235, 230]}}
  - {name: receptor_gl, box: {size: [0.018, 0.016, 0.012]}, pose: {xyz: [-0.223, -0.06, 0.026]}, material: {color: [235, 235, 230]}}
  - {name: receptor_br, box: {size: [0.018, 0.016, 0.012]}, pose: {xyz: [0.183, -0.06, 0.026]}, material: {color: [235, 235, 230]}}
  - {name: receptor_gr, box: {size: [0.018, 0.016, 0.012]}, pose: {xyz: [0.203, 0.08, 0.026]}, material: {color: [235, 235, 230]}}
  # cable holders: two posts and a bar 6-8 mm above the board; the cable passes under the bar
  - {name: holder_b1_post_a, box: {size: [0.004, 0.004, 0.008]}, pose: {xyz: [-0.10, 0.066, 0.024]}, material: {color: [70, 70, 75]}}
  - {name: holder_b1_post_b, box: {size: [0.004, 0.004, 0.008]}, pose: {xyz: [-0.10, 0.054, 0.024]}, material: {color: [70, 70, 75]}}
  - {name: holder_b1_bar, box: {size: [0.004, 0.016, 0.002]}, pose: {xyz: [-0.10, 0.06, 0.029]}, material: {color: [70, 70, 75]}}
  - {name: holder_b2_post_a, box: {size: [0.004, 0.004, 0.008]}, pose: {xyz: [0.11, -0.054, 0.024]}, material: {color: [70, 70, 75]}}
  - {name: holder_b2_post_b, box: {size: [0.004, 0.004, 0.008]}, pose: {xyz: [0.11, -0.066, 0.024]}, material: {color: [70, 70, 75]}}
  - {name: holder_b2_bar, box: {size: [0.004, 0.016, 0.002]}, pose: {xyz: [0.11, -0.06, 0.029]}, material: {color: [70, 70, 75]}}
  - {name: holder_g1_post_a, box: {size: [0.004, 0.004, 0.008]}, pose: {xyz: [-0.10, -0.054, 0.024]}, material: {color: [70, 70, 75]}}
  - {name: holder_g1_post_b, box: {size: [0.004, 0.004, 0.008]}, pose: {xyz: [-0.10, -0.066, 0.024]}, material: {color: [70, 70, 75]}}
  - {name: holder_g1_bar, box: {size: [0.004, 0.016, 0.002]}, pose: {xyz: [-0.10, -0.06, 0.029]}, material: {color: [70, 70, 75]}}
  - {name: holder_g2_post_a, box: {size: [0.004, 0.004, 0.008]}, pose: {xyz: [0.11, 0.086, 0.024]}, material: {color: [70, 70, 75]}}
  - {name: holder_g2_post_b, box: {size: [0.004, 0.004, 0.008]}, pose: {xyz: [0.11, 0.074, 0.024]}, material: {color: [70, 70, 75]}}
  - {name: holder_g2_bar, box: {size: [0.004, 0.016, 0.002]}, pose: {xyz: [0.11, 0.08, 0.029]}, material: {color: [70, 70, 75]}}

harnesses:
  - name: blue
    kind: cable
    radius_m: 0.0013
    board_z: 0.02
    route: [[-0.20, 0.06], [-0.15, 0.06], [-0.10, 0.06], [-0.05, 0.05], [0.0, 0.0], [0.03, -0.04], [0.07, -0.06], [0.11, -0.06], [0.16, -0.06]]
    material: {color: [35, 70, 200]}
  - name: green
    kind: cable
    radius_m: 0.00115
    board_z: 0.02
    route: [[-0.20, -0.06], [-0.15, -0.06], [-0.10, -0.06], [-0.05, -0.05], [0.0, 0.0], [0.03, 0.04], [0.06, 0.075], [0.11, 0.08], [0.18, 0.08]]
    material: {color: [40, 160, 70]}

scanner_stations:   # 13 camera positions along the board, 0.2 m above it
  - {name: c01, pose: {xyz: [-0.24, -0.04, 0.22]}, look_at: [-0.24, 0.01, 0.02]}
  - {name: c02, pose: {xyz: [-0.20, -0.04, 0.22]}, look_at: [-0.20, 0.01, 0.02]}
  - {name: c03, pose: {xyz: [-0.16, -0.04, 0.22]}, look_at: [-0.16, 0.01, 0.02]}
  - {name: c04, pose: {xyz: [-0.12, -0.04, 0.22]}, look_at: [-0.12, 0.01, 0.02]}
  - {name: c05, pose: {xyz: [-0.08, -0.04, 0.22]}, look_at: [-0.08, 0.01, 0.02]}
  - {name: c06, pose: {xyz: [-0.04, -0.04, 0.22]}, look_at: [-0.04, 0.01, 0.02]}
  - {name: c07, pose: {xyz: [0.00, -0.04, 0.22]}, look_at: [0.00, 0.01, 0.02]}
  - {name: c08, pose: {xyz: [0.04, -0.04, 0.22]}, look_at: [0.04, 0.01, 0.02]}
  - {name: c09, pose: {xyz: [0.08, -0.04, 0.22]}, look_at: [0.08, 0.01, 0.02]}
  - {name: c10, pose: {xyz: [0.12, -0.04, 0.22]}, look_at: [0.12, 0.01, 0.02]}
  - {name: c11, pose: {xyz: [0.16, -0.04, 0.22]}, look_at: [0.16, 0.01, 0.02]}
  - {name: c12, pose: {xyz: [0.20, -0.04, 0.22]}, look_at: [0.20, 0.01, 0.02]}
  - {name: c13, pose: {xyz: [0.24, -0.04, 0.22]}, look_at: [0.24, 0.01, 0.02]}
