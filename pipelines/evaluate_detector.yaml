# Scores the shipped detector as pipelines run it: the held-out (val) split of the simulated cell's
# VOC dataset (pipelines/make_dataset.yaml) through ssd_detector, with Pascal VOC's mAP@0.5.
#
#   build/bin/pipe-run pipelines/evaluate_detector.yaml
#   build/bin/pipe-run pipelines/evaluate_detector.yaml --set data.max_images=100 --set eval.folder=/tmp/eval
#   build/bin/pipe-run pipelines/evaluate_detector.yaml --set eval.min_map=0.95      # fail below 0.95
#
# Writes report.md (per class: ground truth, detections, TP/FP, recall, AP both ways; mAP) and
# per_class.csv to eval.folder. The detector keeps candidates down to a score of 0.01 here, as VOC
# evaluations do (the whole precision/recall curve counts); the model's own detector.yaml threshold
# is for pipelines that act on detections. See docs/training.md.
pipekit: 1
name: evaluate_detector
nodes:
  data:
    type: voc_source
    params: {folder: ../datasets/sim_voc/VOCdevkit/VOC2007, split: val}
  detector:
    type: ssd_detector
    params: {model_config: ../models/tabletop20_ssd/detector.yaml, score_threshold: 0.01, top_k: 200}
    inputs: {image: data.image}
  eval:
    type: detection_eval
    params:
      folder: ../build/evaluate_detector
      labels: ../models/tabletop20_ssd/labels.txt
      title: "tabletop20_ssd on the simulated cell's held-out images (val split)"
      iou_threshold: 0.5
      min_map: 0
    inputs: {detections: detector.detections, ground_truth: data.ground_truth}
