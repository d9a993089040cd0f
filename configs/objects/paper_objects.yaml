# The paper's 20 objects (Huang et al. 2019): object k of its Table 3 is class k here, with that
# table's true height. Shapes, sizes and colours are ours, chosen to be typical of each kind (cans,
# bottles, paper boxes) and different enough from one another for a detector to tell them apart.
# Loaded by pipekit::sim::load_catalogue; the format is in docs/sim-world.md ("Object catalogue").
#
# Units: millimetres; colours 0 ... 255 (r, g, b). Each object's frame O is the centre of its bottom
# face, z along its axis. A part is a frustum (a truncated cone from z_mm up by height_mm; radius_mm
# for a cylinder) or a box (size_mm, standing on z_mm); both may be moved off the axis (xy_mm), boxes
# turned (yaw_deg).
#
# The loader checks every number against the parts: the lowest part starts at 0, the highest ends at
# height_mm, and grip_width_mm is the parts' narrowest width at grasp_height_mm (within 0.5 mm), so a
# typo in a size cannot go unnoticed. grasp_height_mm is a nominal grasp (60 % of the height, the
# waist for object 13). Every grip width is at most 80 mm: the gripper's jaws open to 100 mm.
#
# ir_reflectivity and specularity (0 ... 1) feed the simulated time-of-flight camera: clear PET and
# dark glass return little infrared and are glossy; paper is matte.
name: paper_objects
classes:
  # 1: 330 ml can, 66 mm
  - class_id: 1
    name: pepsi_can
    height_mm: 115.5
    grip_width_mm: 66
    grasp_height_mm: 69.3
    materials:
      body: {base: [10, 50, 150], accent: [200, 20, 45], pattern: label, ir_reflectivity: 0.6, specularity: 0.55}
      metal: {base: [195, 195, 200], ir_reflectivity: 0.7, specularity: 0.7}
    parts:
      - {frustum: {z_mm: 0, height_mm: 6, radius_bottom_mm: 28, radius_top_mm: 33}, material: metal}
      - {frustum: {z_mm: 6, height_mm: 99.5, radius_mm: 33}, material: body}
      - {frustum: {z_mm: 105.5, height_mm: 7.5, radius_bottom_mm: 33, radius_top_mm: 28}, material: metal}
      - {frustum: {z_mm: 113, height_mm: 2.5, radius_mm: 28}, material: metal}
  # 2: 250 ml slim can, 53 mm
  - class_id: 2
    name: coffee_can
    height_mm: 127.5
    grip_width_mm: 53
    grasp_height_mm: 76.5
    materials:
      body: {base: [105, 65, 35], accent: [230, 210, 170], pattern: bands, ir_reflectivity: 0.6, specularity: 0.55, period_mm: 24}
      metal: {base: [195, 195, 200], ir_reflectivity: 0.7, specularity: 0.7}
    parts:
      - {frustum: {z_mm: 0, height_mm: 5, radius_bottom_mm: 21.5, radius_top_mm: 26.5}, material: metal}
      - {frustum: {z_mm: 5, height_mm: 114.5, radius_mm: 26.5}, material: body}
      - {frustum: {z_mm: 119.5, height_mm: 5.5, radius_bottom_mm: 26.5, radius_top_mm: 21.5}, material: metal}
      - {frustum: {z_mm: 125, height_mm: 2.5, radius_mm: 21.5}, material: metal}
  # 3: 250 ml slim can, 53 mm
  - class_id: 3
    name: energy_drink_can
    height_mm: 133.2
    grip_width_mm: 53
    grasp_height_mm: 79.92
    materials:
      body: {base: [30, 50, 125], accent: [185, 185, 195], pattern: checker, ir_reflectivity: 0.6, specularity: 0.55, period_mm: 16}
      metal: {base: [195, 195, 200], ir_reflectivity: 0.7, specularity: 0.7}
    parts:
      - {frustum: {z_mm: 0, height_mm: 5, radius_bottom_mm: 21.5, radius_top_mm: 26.5}, material: metal}
      - {frustum: {z_mm: 5, height_mm: 120.2, radius_mm: 26.5}, material: body}
      - {frustum: {z_mm: 125.2, height_mm: 5.5, radius_bottom_mm: 26.5, radius_top_mm: 21.5}, material: metal}
      - {frustum: {z_mm: 130.7, height_mm: 2.5, radius_mm: 21.5}, material: metal}
  # 4: 330 ml can, 66 mm
  - class_id: 4
    name: coke_can
    height_mm: 115.5
    grip_width_mm: 66
    grasp_height_mm: 69.3
    materials:
      body: {base: [200, 15, 30], accent: [240, 240, 240], pattern: label, ir_reflectivity: 0.6, specularity: 0.55}
      metal: {base: [195, 195, 200], ir_reflectivity: 0.7, specularity: 0.7}
    parts:
      - {frustum: {z_mm: 0, height_mm: 6, radius_bottom_mm: 28, radius_top_mm: 33}, material: metal}
      - {frustum: {z_mm: 6, height_mm: 99.5, radius_mm: 33}, material: body}
      - {frustum: {z_mm: 105.5, height_mm: 7.5, radius_bottom_mm: 33, radius_top_mm: 28}, material: metal}
      - {frustum: {z_mm: 113, height_mm: 2.5, radius_mm: 28}, material: metal}
  # 5: 550 ml clear PET water bottle: weak, glossy returns
  - class_id: 5
    name: water_bottle
    height_mm: 218.5
    grip_width_mm: 64
    grasp_height_mm: 131.1
    materials:
      body: {base: [200, 222, 232], accent: [30, 90, 200], pattern: label, ir_reflectivity: 0.35, specularity: 0.6}
      cap: {base: [25, 70, 190], ir_reflectivity: 0.7, specularity: 0.2}
    parts:
      - {frustum: {z_mm: 0, height_mm: 140, radius_mm: 32}, material: body}
      - {frustum: {z_mm: 140, height_mm: 40, radius_bottom_mm: 32, radius_top_mm: 14}, material: body}
      - {frustum: {z_mm: 180, height_mm: 23.5, radius_mm: 13}, material: body}
      - {frustum: {z_mm: 203.5, height_mm: 15, radius_mm: 15}, material: cap}
  # 6: 500 ml PET bottle, green label
  - class_id: 6
    name: green_tea_bottle
    height_mm: 227.7
    grip_width_mm: 66
    grasp_height_mm: 136.62
    materials:
      body: {base: [40, 140, 60], accent: [240, 230, 200], pattern: label, ir_reflectivity: 0.6, specularity: 0.3}
      cap: {base: [245, 245, 245], ir_reflectivity: 0.7, specularity: 0.2}
    parts:
      - {frustum: {z_mm: 0, height_mm: 150, radius_mm: 33}, material: body}
      - {frustum: {z_mm: 150, height_mm: 40, radius_bottom_mm: 33, radius_top_mm: 14.5}, material: body}
      - {frustum: {z_mm: 190, height_mm: 22.7, radius_mm: 13.5}, material: body}
      - {frustum: {z_mm: 212.7, height_mm: 15, radius_mm: 15}, material: cap}
  # 7: 500 ml dark cola in PET: dark and glossy, few returns
  - class_id: 7
    name: cola_bottle
    height_mm: 227.5
    grip_width_mm: 65
    grasp_height_mm: 136.5
    materials:
      body: {base: [40, 20, 15], accent: [200, 20, 30], pattern: label, ir_reflectivity: 0.25, specularity: 0.5}
      cap: {base: [200, 20, 30], ir_reflectivity: 0.7, specularity: 0.2}
    parts:
      - {frustum: {z_mm: 0, height_mm: 150, radius_mm: 32.5}, material: body}
      - {frustum: {z_mm: 150, height_mm: 35, radius_bottom_mm: 32.5, radius_top_mm: 14}, material: body}
      - {frustum: {z_mm: 185, height_mm: 27.5, radius_mm: 13}, material: body}
      - {frustum: {z_mm: 212.5, height_mm: 15, radius_mm: 15}, material: cap}
  # 8: opaque white HDPE bottle with pink bands
  - class_id: 8
    name: yogurt_drink_bottle
    height_mm: 178.6
    grip_width_mm: 58
    grasp_height_mm: 107.16
    materials:
      body: {base: [235, 235, 228], accent: [230, 120, 150], pattern: bands, ir_reflectivity: 0.85, specularity: 0.15, period_mm: 25}
      cap: {base: [230, 120, 150], ir_reflectivity: 0.7, specularity: 0.2}
    parts:
      - {frustum: {z_mm: 0, height_mm: 120, radius_mm: 29}, material: body}
      - {frustum: {z_mm: 120, height_mm: 30, radius_bottom_mm: 29, radius_top_mm: 16}, material: body}
      - {frustum: {z_mm: 150, height_mm: 13.6, radius_mm: 15}, material: body}
      - {frustum: {z_mm: 163.6, height_mm: 15, radius_mm: 17}, material: cap}
  # 9: 600 ml sports drink, sports cap
  - class_id: 9
    name: sports_drink_bottle
    height_mm: 220.5
    grip_width_mm: 68
    grasp_height_mm: 132.3
    materials:
      body: {base: [30, 110, 210], accent: [245, 245, 245], pattern: label, ir_reflectivity: 0.6, specularity: 0.3}
      cap: {base: [245, 245, 245], ir_reflectivity: 0.7, specularity: 0.2}
    parts:
      - {frustum: {z_mm: 0, height_mm: 135, radius_mm: 34}, material: body}
      - {frustum: {z_mm: 135, height_mm: 40, radius_bottom_mm: 34, radius_top_mm: 16}, material: body}
      - {frustum: {z_mm: 175, height_mm: 25.5, radius_mm: 15}, material: body}
      - {frustum: {z_mm: 200.5, height_mm: 20, radius_mm: 17}, material: cap}
  # 10: 250 ml paper carton
  - class_id: 10
    name: juice_box
    height_mm: 146.5
    grip_width_mm: 40
    grasp_height_mm: 87.9
    materials:
      paper: {base: [240, 140, 20], accent: [60, 160, 60], pattern: stripes, ir_reflectivity: 0.8, specularity: 0.05, period_mm: 20}
    parts:
      - {box: {size_mm: [63, 40, 146.5]}, material: paper}
  # 11: paper milk carton
  - class_id: 11
    name: milk_box
    height_mm: 137.5
    grip_width_mm: 45
    grasp_height_mm: 82.5
    materials:
      paper: {base: [245, 245, 245], accent: [40, 80, 180], pattern: label, ir_reflectivity: 0.8, specularity: 0.05}
    parts:
      - {box: {size_mm: [60, 45, 137.5]}, material: paper}
  # 12: paper box of tea bags
  - class_id: 12
    name: tea_box
    height_mm: 180
    grip_width_mm: 50
    grasp_height_mm: 108
    materials:
      paper: {base: [170, 30, 40], accent: [220, 180, 60], pattern: checker, ir_reflectivity: 0.8, specularity: 0.05, period_mm: 30}
    parts:
      - {box: {size_mm: [80, 50, 180]}, material: paper}
  # 13: concave: two frusta meeting at a narrow waist, grasped at the waist (the paper's hardest object)
  - class_id: 13
    name: waisted_cup
    height_mm: 162.2
    grip_width_mm: 44
    grasp_height_mm: 81.1
    materials:
      body: {base: [130, 60, 160], accent: [240, 240, 240], pattern: stripes, period_mm: 18, ir_reflectivity: 0.7, specularity: 0.35}
    parts:
      - {frustum: {z_mm: 0, height_mm: 81.1, radius_bottom_mm: 38, radius_top_mm: 22}, material: body}
      - {frustum: {z_mm: 81.1, height_mm: 81.1, radius_bottom_mm: 22, radius_top_mm: 38}, material: body}
  # 14: dark glass bottle: dark and glossy
  - class_id: 14
    name: soy_sauce_bottle
    height_mm: 196.2
    grip_width_mm: 60
    grasp_height_mm: 117.72
    materials:
      body: {base: [50, 25, 15], accent: [230, 200, 60], pattern: label, ir_reflectivity: 0.3, specularity: 0.6}
      cap: {base: [200, 30, 30], ir_reflectivity: 0.7, specularity: 0.2}
    parts:
      - {frustum: {z_mm: 0, height_mm: 120, radius_mm: 30}, material: body}
      - {frustum: {z_mm: 120, height_mm: 30, radius_bottom_mm: 30, radius_top_mm: 12}, material: body}
      - {frustum: {z_mm: 150, height_mm: 34.2, radius_mm: 11}, material: body}
      - {frustum: {z_mm: 184.2, height_mm: 12, radius_mm: 13}, material: cap}
  # 15: 1 l translucent juice bottle, the widest grasp (80 mm)
  - class_id: 15
    name: juice_bottle
    height_mm: 232.1
    grip_width_mm: 80
    grasp_height_mm: 139.26
    materials:
      body: {base: [250, 160, 40], accent: [40, 120, 40], pattern: label, ir_reflectivity: 0.5, specularity: 0.35}
      cap: {base: [40, 120, 40], ir_reflectivity: 0.7, specularity: 0.2}
    parts:
      - {frustum: {z_mm: 0, height_mm: 160, radius_mm: 40}, material: body}
      - {frustum: {z_mm: 160, height_mm: 40, radius_bottom_mm: 40, radius_top_mm: 17}, material: body}
      - {frustum: {z_mm: 200, height_mm: 17.1, radius_mm: 16}, material: body}
      - {frustum: {z_mm: 217.1, height_mm: 15, radius_mm: 19}, material: cap}
  # 16: squeeze bottle with a flip cap
  - class_id: 16
    name: ketchup_bottle
    height_mm: 209.3
    grip_width_mm: 60
    grasp_height_mm: 125.58
    materials:
      body: {base: [190, 20, 20], accent: [245, 245, 245], pattern: label, ir_reflectivity: 0.6, specularity: 0.4}
      cap: {base: [245, 245, 245], ir_reflectivity: 0.7, specularity: 0.2}
    parts:
      - {frustum: {z_mm: 0, height_mm: 150, radius_mm: 30}, material: body}
      - {frustum: {z_mm: 150, height_mm: 30, radius_bottom_mm: 30, radius_top_mm: 18}, material: body}
      - {frustum: {z_mm: 180, height_mm: 5, radius_mm: 17}, material: body}
      - {frustum: {z_mm: 185, height_mm: 24.3, radius_mm: 18}, material: cap}
  # 17: wide-mouth milk tea bottle
  - class_id: 17
    name: milk_tea_bottle
    height_mm: 182.2
    grip_width_mm: 72
    grasp_height_mm: 109.32
    materials:
      body: {base: [210, 180, 140], accent: [120, 70, 40], pattern: label, ir_reflectivity: 0.6, specularity: 0.3}
      cap: {base: [120, 70, 40], ir_reflectivity: 0.7, specularity: 0.2}
    parts:
      - {frustum: {z_mm: 0, height_mm: 115, radius_mm: 36}, material: body}
      - {frustum: {z_mm: 115, height_mm: 35, radius_bottom_mm: 36, radius_top_mm: 20}, material: body}
      - {frustum: {z_mm: 150, height_mm: 17.2, radius_mm: 19}, material: body}
      - {frustum: {z_mm: 167.2, height_mm: 15, radius_mm: 21}, material: cap}
  # 18: 1.5 l clear PET water bottle
  - class_id: 18
    name: large_water_bottle
    height_mm: 235.5
    grip_width_mm: 76
    grasp_height_mm: 141.3
    materials:
      body: {base: [190, 215, 235], accent: [20, 100, 200], pattern: label, ir_reflectivity: 0.35, specularity: 0.6}
      cap: {base: [20, 100, 200], ir_reflectivity: 0.7, specularity: 0.2}
    parts:
      - {frustum: {z_mm: 0, height_mm: 150, radius_mm: 38}, material: body}
      - {frustum: {z_mm: 150, height_mm: 50, radius_bottom_mm: 38, radius_top_mm: 14}, material: body}
      - {frustum: {z_mm: 200, height_mm: 20.5, radius_mm: 13}, material: body}
      - {frustum: {z_mm: 220.5, height_mm: 15, radius_mm: 15}, material: cap}
  # 19: paper biscuit box
  - class_id: 19
    name: biscuit_box
    height_mm: 115.6
    grip_width_mm: 55
    grasp_height_mm: 69.36
    materials:
      paper: {base: [240, 200, 40], accent: [200, 30, 30], pattern: checker, ir_reflectivity: 0.8, specularity: 0.05, period_mm: 20}
    parts:
      - {box: {size_mm: [90, 55, 115.6]}, material: paper}
  # 20: instant noodle cup, wider at the top
  - class_id: 20
    name: noodle_cup
    height_mm: 121.4
    grip_width_mm: 75.4
    grasp_height_mm: 72.84
    materials:
      body: {base: [245, 240, 225], accent: [210, 40, 30], pattern: label, ir_reflectivity: 0.85, specularity: 0.1}
      lid: {base: [200, 200, 205], ir_reflectivity: 0.7, specularity: 0.6}
    parts:
      - {frustum: {z_mm: 0, height_mm: 117.4, radius_bottom_mm: 34, radius_top_mm: 40}, material: body}
      - {frustum: {z_mm: 117.4, height_mm: 4, radius_mm: 40.5}, material: lid}
