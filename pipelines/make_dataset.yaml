# Training data for the detector, made as the paper made its own (449 photographs, each augmented to
# 9 images: 4,041, split 70 / 30), from the simulated cell instead of a camera: a new random scene
# before every frame, each frame labelled from the simulator's ground truth, rotated by +10 and
# -10 deg, noised and blurred, and written as a Pascal VOC dataset, split by original scene.
#
#   build/bin/pipe-run pipelines/make_dataset.yaml
#   build/bin/pipe-run pipelines/make_dataset.yaml --set writer.folder=/tmp/voc
#   build/bin/pipe-run pipelines/make_dataset.yaml --set camera.frames=20 --set writer.expected_images=180
#
# The dataset lands in datasets/sim_voc/VOCdevkit/VOC2007/ (relative to this file's folder, so the
# repository's datasets/), the layout torchvision's VOCDetection and most training tools read. The
# writer refuses a folder that is not empty: pass --set writer.overwrite=true to replace a dataset.
# See docs/dataset.md.
pipekit: 1
name: make_dataset
resources:
  world: {type: sim_world, params: {scene: ../configs/scenes/paper.yaml}}
nodes:
  camera:
    type: sim_kinect
    resources: {world: world}
    params: {camera: ../configs/cameras/kinect_v2_sim.yaml, frames: 449, seed: 1, scatter_every: 1}
  annotate:
    type: annotate
    # Objects less than a quarter visible are not labelled; those less than half visible are
    # labelled "difficult" (ignored by VOC's evaluation).
    params: {min_visible_fraction: 0.25, difficult_visible_fraction: 0.5, min_box_px: 8, name_pattern: "{frame:06}"}
    inputs: {image: camera.color, ground_truth: camera.ground_truth, labels: camera.labels}
  augment:
    type: augment
    params: {angles_deg: [10, -10], noise_sigma: 8, blur_kernel_px: 5, blur_sigma_px: 1.5, seed: 1}
    inputs: {annotated: annotate.annotated, masks: annotate.masks}
  writer:
    type: voc_writer
    params:
      folder: ../datasets/sim_voc
      layout: devkit
      year: "2007"
      train_fraction: 0.7
      seed: 1
      expected_images: 4041        # 449 frames x 9; change with camera.frames
      jpeg_quality: 90             # ~270 KB a 1920x1080 image, ~1.1 GB in all (95: about twice that)
      # The paper's 20 objects in class-id order (configs/objects/paper_objects.yaml): the label
      # map lists them all, and a label the catalogue does not have stops the run.
      classes: [pepsi_can, coffee_can, energy_drink_can, coke_can, water_bottle, green_tea_bottle, cola_bottle,
                yogurt_drink_bottle, sports_drink_bottle, juice_box, milk_box, tea_box, waisted_cup,
                soy_sauce_bottle, juice_bottle, ketchup_bottle, milk_tea_bottle, large_water_bottle, biscuit_box,
                noodle_cup]
    inputs: {annotated: augment.augmented}
