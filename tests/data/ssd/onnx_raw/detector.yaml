# ssd_detector parameters for this test model (written by tools/ssd/make_test_models.py)
model: model.onnx
priors:
  steps: [16, 32]
  feature_maps: [[3, 2], [2, 1]]
  min_sizes: [[16], [32]]
  max_sizes: [[32], [48]]
  aspect_ratios: [[2], [2]]
  clip: false
variances: [0.1, 0.2]
labels: labels.txt
input_size: [48, 32]
mean: [0, 0, 0]
scale: 0.00392156862745098
swap_rb: true
score_threshold: 0.5
nms_threshold: 0.45
top_k: 200
