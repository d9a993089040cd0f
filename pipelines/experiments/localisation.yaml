# The paper's localisation experiment (Huang et al. 2019, section 5.2, Tables 2 and 3, Fig. 10) on the
# simulated cell, noise on: each of the 20 objects in turn stands alone at each of the paper's four
# marked positions, (0.8, 0.2), (0.75, 0.35), (0.5, 0.7) and (0.6, 0.6) m, and is measured on 5 frames.
# The oracle detector (gt_detections) gives the true boxes, so the figures are the localisation's
# alone; the two depth samplers measure the same frames side by side, each scored by its own eval:
#   paper: center_depth_sampler, the paper's method (median depth at the box centre, depth registered
#          to the colour camera by depth_to_color);
#   pcl:   pcl_depth_sampler (the object's own points, table removed; the raw depth image).
# Each eval writes <name>.csv (one row per measurement), <name>_trials.csv, <name>.md (the report, the
# paper's numbers beside ours) and <name>_fig10.png into build/experiments/localisation/.
#
#   pipe-run pipelines/experiments/localisation.yaml --deterministic          # 80 trials, 400 frames
#   pipe-run pipelines/experiments/localisation.yaml --deterministic \
#       --set protocol.objects=[1,5,13] --set protocol.frames_per_trial=1 \
#       --set eval_center.expected_trials=12 --set eval_pcl.expected_trials=12   # reduced (CI)
#
# The run ends when the protocol has measured its last trial; it exits non-zero when an eval's
# max_mae_* threshold is exceeded or a trial is missing. It is exact without --deterministic too (the
# protocol skips frames the camera drew before the world changed); --deterministic makes it repeatable
# and as fast as the machine allows. See docs/experiments.md and docs/accuracy.md.
pipekit: 1
name: localisation

resources:
  # The paper scene's default placement holds all 20 objects; the protocol parks all but one.
  world: {type: sim_world, params: {scene: ../../configs/scenes/paper.yaml}}

nodes:
  camera:
    type: sim_kinect
    params: {camera: ../../configs/cameras/kinect_v2_sim.yaml, seed: 1, frames: 0}

  protocol:
    type: localisation_protocol
    params: {frames_per_trial: 5}
    inputs: {ground_truth: camera.ground_truth}

  detector:
    type: gt_detections
    params: {min_visible_fraction: 0.5}
    inputs: {ground_truth: protocol.ground_truth, info: camera.info}

  # The paper's method: the median depth of a 5 x 5 window at the box centre of the registered depth.
  register:
    type: depth_to_color
    inputs: {depth: camera.depth, info: camera.info}
  sampler_center:
    type: center_depth_sampler
    inputs: {detections: detector.detections, depth: register.registered, info: camera.info}
  localiser_center:
    type: pixel_to_base
    params: {calibration: ../../configs/calib/sim_cell.yaml}
    inputs: {samples: sampler_center.samples}
  eval_center:
    type: localisation_eval
    params:
      folder: ../../build/experiments/localisation
      name: center_depth_sampler
      method: center_depth_sampler
      expected_trials: 80
    inputs: {objects: localiser_center.objects, ground_truth: protocol.ground_truth}

  # The point-cloud sampler on the raw depth image.
  sampler_pcl:
    type: pcl_depth_sampler
    params: {calibration: ../../configs/calib/sim_cell.yaml,
             box_labels: [juice_box, milk_box, tea_box, biscuit_box]}
    inputs: {detections: detector.detections, depth: camera.depth, info: camera.info}
  localiser_pcl:
    type: pixel_to_base
    params: {calibration: ../../configs/calib/sim_cell.yaml}
    inputs: {samples: sampler_pcl.samples}
  eval_pcl:
    type: localisation_eval
    params:
      folder: ../../build/experiments/localisation
      name: pcl_depth_sampler
      method: pcl_depth_sampler
      expected_trials: 80
      # The target (x, y <= 1.5 mm, height <= 2 mm): the run exits 1 when it is not met.
      max_mae_x_mm: 1.5
      max_mae_y_mm: 1.5
      max_mae_height_mm: 2.0
    inputs: {objects: localiser_pcl.objects, ground_truth: protocol.ground_truth}
