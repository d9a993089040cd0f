# Camera intrinsics by Zhang's method from a folder of chessboard pictures: each image is searched for
# the board (sub-pixel corners), views without it are reported and skipped, and OpenCV's calibrateCamera
# gives the camera matrix, the distortion (k1, k2, p1, p2, k3), the RMS and per-view reprojection errors,
# written as a YAML report (chessboard_detector's `intrinsics` parameter reads it back).
#
# Default input: the colour frames calibrate_hand_eye.yaml saved of the simulated cell's board (11 x 8
# squares of 30 mm), compared with the simulated camera's true intrinsics:
#
#   pipe-run pipelines/calibrate_hand_eye.yaml --deterministic     # saves build/calib_views/pose_*.png
#   pipe-run pipelines/calibrate_intrinsics.yaml
#
# OpenCV's sample photographs (Debian package opencv-doc: 9 x 6 inner corners = 10 x 7 squares of 25 mm),
# compared with OpenCV's own calibration of them (left_intrinsics.yml); the 23 x 23 corner window is the
# one OpenCV's calibration sample uses:
#
#   pipe-run pipelines/calibrate_intrinsics.yaml \
#     --set images.folder=/usr/share/doc/opencv-doc/examples/data --set 'images.pattern=left[0-9]*.jpg' \
#     --set 'detector.squares=[10, 7]' --set detector.square_mm=25 --set detector.subpix_half_window_px=11 \
#     --set intrinsics.reference=/usr/share/doc/opencv-doc/examples/data/left_intrinsics.yml \
#     --set intrinsics.output="$PWD/build/calib/opencv_left_intrinsics.yaml"   # --set paths: absolute
pipekit: 1
name: calibrate_intrinsics

nodes:
  images:
    type: calibration_images
    params: {folder: ../build/calib_views, pattern: "*.png", frame_id: color}

  # Adaptive thresholding off: on a noisy 1920 x 1080 frame it can take seconds per image (OpenCV's
  # sample photographs are found without it too).
  detector:
    type: chessboard_detector
    params: {squares: [11, 8], square_mm: 30, subpix_half_window_px: 5, adaptive_threshold: false}
    inputs: {image: images.image, name: images.name}

  intrinsics:
    type: intrinsics_calibrator
    params:
      output: ../build/calib/intrinsics.yaml
      min_views: 10
      # What the estimate is compared with: the simulated camera's true intrinsics.
      reference: ../configs/cameras/kinect_v2_sim.yaml
      reference_section: color
    inputs: {view: detector.view}
