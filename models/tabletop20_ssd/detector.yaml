# ssd_detector parameters for this model (written by tools/ssd/train.py; see docs/training.md).
# Paths are relative to this file.
model: model.onnx
labels: labels.txt
input_size: [384, 256]      # [W, H] network input
roi: [592, 240, 768, 512]   # [x, y, w, h] colour-image px cropped before the resize
swap_rb: true
mean: [127.5, 127.5, 127.5]   # per channel, network channel order
scale: 0.00784313725490196
priors:
  steps: [8, 16, 32]
  feature_maps: [[48, 32], [24, 16], [12, 8]]
  min_sizes: [[24], [40, 56], [80, 112]]
  max_sizes: [[40], [56, 80], [112, 160]]
  aspect_ratios: [[0.5], [0.5, 0.3333333333333333], [0.5, 0.3333333333333333]]
  clip: false
  flip: false
variances: [0.1, 0.2]
score_threshold: 0.3
nms_threshold: 0.45
top_k: 200
cross_class_nms_threshold: 0.6
