# Perception throughput at full resolution: the simulated Kinect v2 (1920x1080 colour, 512x424 depth,
# the paper's 20 objects on the table, every noise term on) -> the shipped SSD -> pcl_depth_sampler ->
# pixel_to_base, as fast as the camera can render (fps 1000 asks for more than it can give).
#   build/bin/pipe-run bench/perception/perception.yaml --stats
# Results and what they include: docs/benchmarks.md section 12.
pipekit: 1
name: perception_bench
resources:
  world: {type: sim_world, params: {scene: ../../configs/scenes/paper.yaml}}
nodes:
  camera: {type: sim_kinect, params: {camera: ../../configs/cameras/kinect_v2_sim.yaml, frames: 300, fps: 1000}}
  detector: {type: ssd_detector, params: {model_config: ../../models/tabletop20_ssd/detector.yaml}, inputs: {image: camera.color}}
  sampler: {type: pcl_depth_sampler, params: {calibration: ../../configs/calib/sim_cell.yaml, box_labels: [juice_box, milk_box, tea_box, biscuit_box]}, inputs: {detections: detector.detections, depth: camera.depth, info: camera.info}}
  localiser: {type: pixel_to_base, params: {calibration: ../../configs/calib/sim_cell.yaml}, inputs: {samples: sampler.samples}}
  sink: {type: null_sink, inputs: {in: localiser.objects}}
