# Written by hand_eye_calibrator (plugin calibration): the fixed camera in the robot base, eye-to-hand,
# from 20 robot poses (rotation spread 92.3 deg), method park + reprojection refinement.
# Board-in-flange residuals: median 0.254 mm / 0.0463 deg, max 0.829 mm / 0.1189 deg; reprojection RMS 0.183 px.
# Full report (relative to this file): ../../build/calib/sim_cell_hand_eye.report.yaml
camera: "color"
source: "hand-eye calibration, 20 poses, park + reprojection refinement"
X_BC:
  position_m: [1.750079224, 0.450065232, 0.549646129]
  rotation:
    - [-0.000023910985, 0.413533886222, -0.910488728307]
    - [0.999999994630, -0.000081922225, -0.000063469870]
    - [-0.000100836205, -0.910488724936, -0.413533882042]
# Added to every measured range [mm]: the time-of-flight camera's systematic bias, as calibrated.
depth_offset_mm: -4.185
