# Calibration of the simulated cell's Kinect v2 colour camera, read by pixel_to_base (plugin localiser).
#
# This is the camera's nominal pose: the pose the simulated camera is built with
# (configs/cameras/kinect_v2_sim.yaml, X_BC), so it equals the simulator's truth. A real cell's file
# comes from the hand-eye calibration pipeline, which writes the same keys with its own estimate and a
# measured depth offset; localisation figures meant to include calibration error must use such a file.
#
# X_BC: the colour camera's optical frame (z forward, x right, y down) in the robot base {0}.
camera: color
source: nominal pose of the simulated camera (configs/cameras/kinect_v2_sim.yaml)
X_BC:
  position_m: [1.75, 0.45, 0.55]
  rotation:
    - [0.000000, 0.413803, -0.910366]
    - [1.000000, 0.000000, 0.000000]
    - [0.000000, -0.910366, -0.413803]
# Added to every measured range [mm]: the time-of-flight camera's systematic bias, as calibrated.
depth_offset_mm: 0.0
