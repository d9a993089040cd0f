# ssd_detector parameters for this test model (written by tools/ssd/make_test_models.py)
model: model.caffemodel
config: deploy.prototxt
labels: labels.txt
input_size: [48, 32]
mean: [0, 0, 0]
scale: 0.00392156862745098
swap_rb: true
score_threshold: 0.5
nms_threshold: 0.45
top_k: 200
