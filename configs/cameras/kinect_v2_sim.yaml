# The simulated Kinect v2 of the grasping cell (node sim_kinect; docs/sim-camera.md explains every key).
#
# Frames: "color" and "depth" are optical frames (z forward, x right, y down); the robot base {0} has
# z up, and the table top is the plane z = 0 of the paper scene.

# Colour camera: the paper's calibrated intrinsics (Huang et al. 2019); no distortion (the paper prints
# none; a real unit would be calibrated).
color:
  width: 1920
  height: 1080
  fx: 1059.4
  fy: 1068.3
  cx: 965.24
  cy: 523.77
  distortion: [0.0, 0.0, 0.0, 0.0, 0.0]   # k1, k2, p1, p2, k3

# Depth (time-of-flight) camera: typical Kinect v2 factory intrinsics and radial distortion.
depth:
  width: 512
  height: 424
  fx: 365.5
  fy: 365.5
  cx: 254.9
  cy: 205.4
  distortion: [0.0905, -0.268, 0.0, 0.0, 0.0951]

# The depth camera in the colour camera's frame: 52 mm to the colour camera's left (-x), with the
# fraction of a degree of misalignment a real unit has. The depth image must be registered to colour
# with this transform; it is published with every frame in RgbdCameraInfo.
X_CD:
  position_m: [-0.052, 0.0002, 0.0006]
  quaternion_wxyz: [0.9999981, 0.000873, 0.001745, 0.0]

# The colour camera in the robot base.
# The paper's printed extrinsics are not self-consistent (their mean pose does not match the matrix's
# translation, and a camera 1.28 m out along x looking horizontally along -x would see the pick area
# from 0.5-0.8 m, not from the 1.2 m the paper measures). This pose is our own: the camera stands on the
# far side of the table at (1.75, 0.45, 0.55) m, facing the robot (-x), and looks down at the point
# (0.65, 0.45, 0.05) m, the middle of the pick area (x 0.45 ... 0.85 m, y 0.15 ... 0.75 m). The whole
# area is in view (colour pixels u 630 ... 1300, v 320 ... 655 for heights 0 ... 0.235 m), 0.95 ... 1.41 m
# from the camera; a Pepsi can in the middle is ~1.2 m away, as in the paper (1218.75 mm).
# Columns are the optical axes x (right), y (down), z (forward) in the base.
X_BC:
  position_m: [1.75, 0.45, 0.55]
  rotation:
    - [0.000000, 0.413803, -0.910366]
    - [1.000000, 0.000000, 0.000000]
    - [0.000000, -0.910366, -0.413803]

depth_unit_m: 0.001

# Time-of-flight errors (each one switchable on the node).
depth_noise:
  # Axial noise, Fankhauser et al., "Kinect v2 for Mobile Robot Navigation: Evaluation and Modeling",
  # ICAR 2015: sigma_z [mm] = a0 + a1 z + a2 z^2 + angle_mm * z^1.5 * theta^2 / (pi/2 - theta)^2,
  # z [m] depth, theta the incidence angle. 1.3 mm at 1 m, 1.425 mm at 1.5 m, facing the camera.
  axial_a0_mm: 1.5
  axial_a1_mm_per_m: -0.5
  axial_a2_mm_per_m2: 0.3
  axial_angle_mm: 0.1
  # Lateral noise: the return is measured this many pixels (std) away from its pixel (about one pixel,
  # Fankhauser et al. 2015).
  lateral_sigma_px: 0.8
  # Flying pixels (Wasenmueller and Stricker 2016): pixels on a depth edge (a jump of more than
  # flying_edge_mm in their 3x3 window) report a depth between foreground and background.
  flying_edge_mm: 40
  flying_probability: 0.5
  # Missing returns: none beyond grazing_end_deg of incidence (ramping from grazing_start_deg), none
  # when the returned signal ir_reflectivity * cos(theta) / z^2 falls below min_signal (ramping from
  # twice it), and on glossy parts seen near normal incidence (saturation), with probability
  # specularity, when cos(theta) > specular_saturation_cos.
  grazing_start_deg: 70
  grazing_end_deg: 85
  min_signal: 0.08
  specular_saturation_cos: 0.985
  # Systematic range offset (Wasenmueller and Stricker 2016; Corti et al. 2016 report offsets of a
  # few mm that vary with distance and material): bias_mm + bias_mm_per_m * z.
  bias_mm: 3.0
  bias_mm_per_m: 1.0
  # Multipath (Corti et al., RAS 2016): light reaching a point by way of another surface of the same
  # object (a concave waist, the gap under a cap) makes it read long. The error is multipath_max_mm
  # times the cosine-weighted fraction of the hemisphere above the point that such surfaces fill, each
  # weighted by 1 - distance / multipath_range_m (15 fixed directions about the normal).
  multipath_max_mm: 40.0
  multipath_range_m: 0.1
  min_range_m: 0.5
  max_range_m: 4.5

color_model:
  light_direction_B: [0.3, 0.2, 1.0]   # towards the ceiling lights, base frame
  ambient: 0.35
  diffuse: 0.65
  specular_exponent: 40
  specular_strength: 0.8
  noise_sigma: 2.0                     # [8-bit counts] per channel
  blur_sigma_px: 0.0

background:
  floor_below_table_m: 0.75
  wall_x_m: -0.8
  floor: [110, 105, 100]               # RGB
  wall: [205, 200, 190]
  ir_reflectivity: 0.6
