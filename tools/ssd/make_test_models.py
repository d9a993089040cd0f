#!/usr/bin/python3
"""Makes the tiny SSD models the ssd_detector tests load, one per format OpenCV's DNN module reads:

  tests/data/ssd/onnx_raw/     model.onnx (raw heads loc [1,P,4] + conf [1,P,3], torch.onnx.export)
  tests/data/ssd/caffe_do/     deploy.prototxt + model.caffemodel (ending in a DetectionOutput layer)
  tests/data/ssd/bad_layout/  model.onnx: a network whose one output [1, 2, 2, 3] fits neither layout
  tests/data/ssd/tf_do/        frozen_graph.pb + graph.pbtxt (the layout OpenCV reads for the
                               TensorFlow Object Detection API: a text graph with PriorBox and
                               DetectionOutput nodes, the weights in the binary graph)

Each folder also gets labels.txt, detector.yaml (the node's parameters for the model) and
expected.txt: the detections the node must find on the test image (below), computed here from the
known weights with numpy, independently of OpenCV.

The networks are small but real SSDs: average pooling stands in for the backbone, and 1x1 convolutions
predict box offsets and class scores per prior from the pooled colour. Class 1 ("red_block") fires on
red cells, class 2 ("green_block") on green ones, background elsewhere.

The test image (the C++ tests draw the same one): 96 x 64 bgr8, grey (128, 128, 128), a red block
(BGR 0, 0, 255) over x 32 ... 63, y 0 ... 31 and a green block (0, 255, 0) over x 0 ... 31,
y 32 ... 63. The models take a 48 x 32 input: the image is resized by exactly 1/2 (INTER_AREA averages
2 x 2 blocks), so the red block covers network cell (1, 0) and the green cell (0, 1) of the 16-px grid.

Caffe and TensorFlow are not needed: the Caffe NetParameter and TensorFlow GraphDef messages are
written with protobuf from minimal .proto subsets compiled with protoc at run time.

  /usr/bin/python3 tools/ssd/make_test_models.py [--out tests/data/ssd]
"""

import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

W, H = 48, 32          # network input
IMG_W, IMG_H = 96, 64  # test image
LABELS = ["red_block", "green_block"]
C1 = len(LABELS) + 1   # scores per prior, background first
VARIANCES = [0.1, 0.2]
SCORE_THRESHOLD = 0.5
NMS_THRESHOLD = 0.45

# Raw-heads model: two heads.
HEADS = [  # step, [fw, fh], min, max, aspect ratios, pooling (kernel [kh, kw], stride)
    dict(step=16, fm=[3, 2], min=16, max=32, ars=[2.0], kernel=(16, 16), stride=16),
    dict(step=32, fm=[2, 1], min=32, max=48, ars=[2.0], kernel=(32, 32), stride=16),
]
# The Caffe and TensorFlow models: one head (the first).


def test_image():
    """The test image, bgr8 HWC."""
    im = np.full((IMG_H, IMG_W, 3), 128, np.uint8)
    im[0:32, 32:64] = (0, 0, 255)
    im[32:64, 0:32] = (0, 255, 0)
    return im


def network_input(im):
    """Pre-processing of the contract for these models: resize (here an exact 2x2 average), BGR->RGB,
    (x - 0) * 1/255, NCHW."""
    small = im.reshape(H, 2, W, 2, 3).astype(np.float64).mean(axis=(1, 3))
    rgb = small[:, :, ::-1]
    return (rgb / 255.0).transpose(2, 0, 1)[None].astype(np.float32)


def priors_of(heads):
    """The contract's prior order: head, row, column, min square, max square, ar pairs."""
    out = []
    for hd in heads:
        fw, fh = hd["fm"]
        for y in range(fh):
            for x in range(fw):
                cx = (x + 0.5) * hd["step"] / W
                cy = (y + 0.5) * hd["step"] / H
                s = hd["min"]
                out.append((cx, cy, s / W, s / H))
                sm = np.sqrt(s * hd["max"])
                out.append((cx, cy, sm / W, sm / H))
                for ar in hd["ars"]:
                    r = np.sqrt(ar)
                    out.append((cx, cy, s * r / W, s / r / H))
                    out.append((cx, cy, s / r / W, s * r / H))
    return np.array(out, np.float64)


def per_cell(hd):
    return 2 + 2 * len(hd["ars"])


def head_weights(k, hd):
    """Known, all-distinct weights of head k's 1x1 convolutions (distinct, so that no exporter folds
    two equal tensors into one)."""
    n = per_cell(hd)
    rng = np.random.RandomState(100 + k)
    loc_w = (rng.uniform(-0.5, 0.5, size=(4 * n, 3))).astype(np.float32)
    loc_b = (rng.uniform(-0.3, 0.3, size=(4 * n,))).astype(np.float32)
    conf_w = np.zeros((C1 * n, 3), np.float32)
    conf_b = np.zeros((C1 * n,), np.float32)
    for i in range(n):
        e = 0.05 * (i + 1) + 0.01 * k
        # background: a constant; red_block: R - G - B; green_block: G - R - B (on 0 ... 1 input)
        conf_w[i * C1 + 0] = (0.1 + e, 0.2 - e, 0.3 + e)
        conf_b[i * C1 + 0] = 1.5 + e
        conf_w[i * C1 + 1] = (4.0 + e, -4.0 - e, -4.0 + e)
        conf_b[i * C1 + 1] = 0.5 - 0.3 * e
        conf_w[i * C1 + 2] = (-4.0 + e, 4.0 - e, -4.0 - e)
        conf_b[i * C1 + 2] = 0.5 + 0.2 * e
    return loc_w, loc_b, conf_w, conf_b


def avg_pool(x, kernel, stride):
    _, c, h, w = x.shape
    kh, kw = kernel
    oh = (h - kh) // stride + 1
    ow = (w - kw) // stride + 1
    out = np.zeros((1, c, oh, ow), np.float64)
    for y in range(oh):
        for xx in range(ow):
            out[0, :, y, xx] = x[0, :, y * stride:y * stride + kh, xx * stride:xx * stride + kw].mean(axis=(1, 2))
    return out


def heads_forward(x, heads):
    """numpy forward of the raw heads: loc [P, 4], conf [P, C1] (softmax)."""
    locs, confs = [], []
    for k, hd in enumerate(heads):
        f = avg_pool(x.astype(np.float64), hd["kernel"], hd["stride"])[0]  # [3, fh, fw]
        assert list(f.shape[1:]) == [hd["fm"][1], hd["fm"][0]], (f.shape, hd["fm"])
        lw, lb, cw, cb = head_weights(k, hd)
        n = per_cell(hd)
        for y in range(f.shape[1]):
            for xx in range(f.shape[2]):
                v = f[:, y, xx]
                l = lw.astype(np.float64) @ v + lb
                c = cw.astype(np.float64) @ v + cb
                locs.append(l.reshape(n, 4))
                confs.append(c.reshape(n, C1))
    loc = np.concatenate(locs)
    logits = np.concatenate(confs)
    e = np.exp(logits - logits.max(axis=1, keepdims=True))
    return loc, e / e.sum(axis=1, keepdims=True)


def iou(a, b):
    iw = min(a[2], b[2]) - max(a[0], b[0])
    ih = min(a[3], b[3]) - max(a[1], b[1])
    if iw <= 0 or ih <= 0:
        return 0.0
    inter = iw * ih
    return inter / ((a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter)


def decode_nms(loc, conf, priors, score_threshold, nms_threshold, top_k=200):
    """The contract's decoding and per-class greedy NMS; boxes normalised to the input."""
    v0, v1 = VARIANCES
    cx = priors[:, 0] + loc[:, 0] * v0 * priors[:, 2]
    cy = priors[:, 1] + loc[:, 1] * v0 * priors[:, 3]
    w = priors[:, 2] * np.exp(loc[:, 2] * v1)
    h = priors[:, 3] * np.exp(loc[:, 3] * v1)
    boxes = np.stack([cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2], axis=1)
    kept = []
    for c in range(1, conf.shape[1]):
        idx = [i for i in range(len(priors)) if conf[i, c] >= score_threshold]
        idx.sort(key=lambda i: -conf[i, c])
        mine = []
        for i in idx:
            if all(iou(boxes[i], boxes[j]) <= nms_threshold for j in mine):
                mine.append(i)
        kept += [(c, float(conf[i, c]), boxes[i]) for i in mine]
    kept.sort(key=lambda d: -d[1])
    return kept[:top_k]


def write_expected(path, dets, note):
    """expected.txt: one detection a line: class_id label score x1 y1 x2 y2 (pixels of the test image, not
    clipped to it: the node clips to the image it is given)."""
    with open(path, "w") as f:
        f.write("# " + note + "\n# class_id label score x1 y1 x2 y2 (pixels of the 96 x 64 test image, unclipped)\n")
        for c, s, b in dets:
            x1, y1, x2, y2 = (float(b[0] * IMG_W), float(b[1] * IMG_H), float(b[2] * IMG_W), float(b[3] * IMG_H))
            f.write("%d %s %.6f %.4f %.4f %.4f %.4f\n" % (c, LABELS[c - 1], s, x1, y1, x2, y2))


def write_common(folder, model_lines):
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "labels.txt"), "w") as f:
        f.write("\n".join(LABELS) + "\n")
    with open(os.path.join(folder, "detector.yaml"), "w") as f:
        f.write("# ssd_detector parameters for this test model (written by tools/ssd/make_test_models.py)\n")
        f.write("\n".join(model_lines) + "\n")
        f.write("labels: labels.txt\ninput_size: [%d, %d]\nmean: [0, 0, 0]\nscale: %r\nswap_rb: true\n" % (W, H, 1 / 255))
        f.write("score_threshold: %r\nnms_threshold: %r\ntop_k: 200\n" % (SCORE_THRESHOLD, NMS_THRESHOLD))


# --------------------------------------------------------------------------------------------------
# ONNX, raw heads

def make_onnx(folder):
    import torch

    class Ssd(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.pools = torch.nn.ModuleList()
            self.locs = torch.nn.ModuleList()
            self.confs = torch.nn.ModuleList()
            for k, hd in enumerate(HEADS):
                n = per_cell(hd)
                self.pools.append(torch.nn.AvgPool2d(hd["kernel"], hd["stride"]))
                loc = torch.nn.Conv2d(3, 4 * n, 1)
                conf = torch.nn.Conv2d(3, C1 * n, 1)
                lw, lb, cw, cb = head_weights(k, hd)
                with torch.no_grad():
                    loc.weight.copy_(torch.from_numpy(lw).reshape(4 * n, 3, 1, 1))
                    loc.bias.copy_(torch.from_numpy(lb))
                    conf.weight.copy_(torch.from_numpy(cw).reshape(C1 * n, 3, 1, 1))
                    conf.bias.copy_(torch.from_numpy(cb))
                self.locs.append(loc)
                self.confs.append(conf)

        def forward(self, images):
            locs, confs = [], []
            for pool, loc, conf in zip(self.pools, self.locs, self.confs):
                f = pool(images)
                locs.append(loc(f).permute(0, 2, 3, 1).reshape(1, -1, 4))
                confs.append(conf(f).permute(0, 2, 3, 1).reshape(1, -1, C1))
            return torch.cat(locs, 1), torch.softmax(torch.cat(confs, 1), dim=2)

    os.makedirs(folder, exist_ok=True)
    model = Ssd().eval()
    x = torch.from_numpy(network_input(test_image()))
    torch.onnx.export(model, x, os.path.join(folder, "model.onnx"), input_names=["images"],
                      output_names=["loc", "conf"], opset_version=11, do_constant_folding=True)
    with torch.no_grad():
        tl, tc = model(x)
    loc, conf = heads_forward(network_input(test_image()), HEADS)
    assert np.allclose(loc, tl[0].numpy(), atol=1e-5) and np.allclose(conf, tc[0].numpy(), atol=1e-5)
    write_common(folder, [
        "model: model.onnx",
        "priors:",
        "  steps: [%s]" % ", ".join(str(h["step"]) for h in HEADS),
        "  feature_maps: [%s]" % ", ".join("[%d, %d]" % tuple(h["fm"]) for h in HEADS),
        "  min_sizes: [%s]" % ", ".join("[%d]" % h["min"] for h in HEADS),
        "  max_sizes: [%s]" % ", ".join("[%d]" % h["max"] for h in HEADS),
        "  aspect_ratios: [%s]" % ", ".join("[%s]" % ", ".join("%g" % a for a in h["ars"]) for h in HEADS),
        "  clip: false",
        "variances: [%g, %g]" % tuple(VARIANCES),
    ])
    dets = decode_nms(loc, conf, priors_of(HEADS), SCORE_THRESHOLD, NMS_THRESHOLD)
    write_expected(os.path.join(folder, "expected.txt"), dets, "ONNX raw heads, %d priors" % len(loc))
    return dets


# --------------------------------------------------------------------------------------------------
# Caffe, DetectionOutput

CAFFE_PROTO = """
syntax = "proto2";
package caffe;
message BlobShape { repeated int64 dim = 1 [packed = true]; }
message BlobProto { optional BlobShape shape = 7; repeated float data = 5 [packed = true]; }
message LayerParameter {
  optional string name = 1;
  optional string type = 2;
  repeated string bottom = 3;
  repeated string top = 4;
  repeated BlobProto blobs = 7;
}
message NetParameter { optional string name = 1; repeated LayerParameter layer = 100; }
"""


def compile_proto(text, name, tmp):
    path = os.path.join(tmp, name + ".proto")
    with open(path, "w") as f:
        f.write(text)
    subprocess.check_call(["protoc", "--proto_path=" + tmp, "--python_out=" + tmp, path])
    sys.path.insert(0, tmp)
    return __import__(name + "_pb2")


def caffe_prototxt(hd, n):
    kh, kw = hd["kernel"]
    return """name: "tiny_ssd"
layer { name: "data" type: "Input" top: "data" input_param { shape { dim: 1 dim: 3 dim: %(H)d dim: %(W)d } } }
layer { name: "pool1" type: "Pooling" bottom: "data" top: "pool1"
  pooling_param { pool: AVE kernel_h: %(kh)d kernel_w: %(kw)d stride: %(st)d } }
layer { name: "loc1" type: "Convolution" bottom: "pool1" top: "loc1" convolution_param { num_output: %(nl)d kernel_size: 1 } }
layer { name: "loc1_perm" type: "Permute" bottom: "loc1" top: "loc1_perm" permute_param { order: 0 order: 2 order: 3 order: 1 } }
layer { name: "loc1_flat" type: "Flatten" bottom: "loc1_perm" top: "loc1_flat" flatten_param { axis: 1 } }
layer { name: "conf1" type: "Convolution" bottom: "pool1" top: "conf1" convolution_param { num_output: %(nc)d kernel_size: 1 } }
layer { name: "conf1_perm" type: "Permute" bottom: "conf1" top: "conf1_perm" permute_param { order: 0 order: 2 order: 3 order: 1 } }
layer { name: "conf1_flat" type: "Flatten" bottom: "conf1_perm" top: "conf1_flat" flatten_param { axis: 1 } }
layer { name: "prior1" type: "PriorBox" bottom: "pool1" bottom: "data" top: "prior1"
  prior_box_param { min_size: %(min)d max_size: %(max)d aspect_ratio: 2 flip: true clip: false
    variance: %(v0)g variance: %(v0)g variance: %(v1)g variance: %(v1)g step: %(step)d offset: 0.5 } }
layer { name: "conf_reshape" type: "Reshape" bottom: "conf1_flat" top: "conf_reshape" reshape_param { shape { dim: 0 dim: -1 dim: %(C1)d } } }
layer { name: "conf_softmax" type: "Softmax" bottom: "conf_reshape" top: "conf_softmax" softmax_param { axis: 2 } }
layer { name: "conf_flatten" type: "Flatten" bottom: "conf_softmax" top: "conf_flatten" flatten_param { axis: 1 } }
layer { name: "detection_out" type: "DetectionOutput" bottom: "loc1_flat" bottom: "conf_flatten" bottom: "prior1" top: "detection_out"
  detection_output_param { num_classes: %(C1)d share_location: true background_label_id: 0
    nms_param { nms_threshold: %(nms)g top_k: 100 } code_type: CENTER_SIZE keep_top_k: 100 confidence_threshold: 0.01 } }
""" % dict(H=H, W=W, kh=kh, kw=kw, st=hd["stride"], nl=4 * n, nc=C1 * n, min=hd["min"], max=hd["max"],
           v0=VARIANCES[0], v1=VARIANCES[1], step=hd["step"], C1=C1, nms=NMS_THRESHOLD)


def make_caffe(folder, tmp):
    pb = compile_proto(CAFFE_PROTO, "caffe_subset", tmp)
    hd = HEADS[0]
    n = per_cell(hd)
    lw, lb, cw, cb = head_weights(0, hd)
    net = pb.NetParameter(name="tiny_ssd")
    for name, w, b in (("loc1", lw, lb), ("conf1", cw, cb)):
        layer = net.layer.add(name=name, type="Convolution")
        blob = layer.blobs.add()
        blob.shape.dim.extend([w.shape[0], 3, 1, 1])
        blob.data.extend(w.reshape(-1).tolist())
        blob = layer.blobs.add()
        blob.shape.dim.extend([b.shape[0]])
        blob.data.extend(b.tolist())
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "model.caffemodel"), "wb") as f:
        f.write(net.SerializeToString(deterministic=True))
    with open(os.path.join(folder, "deploy.prototxt"), "w") as f:
        f.write(caffe_prototxt(hd, n))
    write_common(folder, ["model: model.caffemodel", "config: deploy.prototxt"])
    loc, conf = heads_forward(network_input(test_image()), [hd])
    dets = decode_nms(loc, conf, priors_of([hd]), SCORE_THRESHOLD, NMS_THRESHOLD)
    write_expected(os.path.join(folder, "expected.txt"), dets, "Caffe DetectionOutput, %d priors" % len(loc))
    return dets


# --------------------------------------------------------------------------------------------------
# TensorFlow Object Detection API layout: frozen_graph.pb holds the weights (Const nodes) and the
# convolutional part as a runnable TensorFlow graph; graph.pbtxt is the text graph OpenCV reads for the
# structure (what tf_text_graph_ssd.py makes from an exported OD API model): the Const weights left out,
# Flatten, PriorBox and DetectionOutput nodes added. As in OD API SSDs, the class scores go through a
# sigmoid, not a softmax.

TF_PROTO = """
syntax = "proto3";
package tensorflow;
enum DataType { DT_INVALID = 0; DT_FLOAT = 1; DT_INT32 = 3; }
message TensorShapeProto { message Dim { int64 size = 1; string name = 2; } repeated Dim dim = 2; bool unknown_rank = 3; }
message TensorProto {
  DataType dtype = 1;
  TensorShapeProto tensor_shape = 2;
  int32 version_number = 3;
  bytes tensor_content = 4;
  repeated float float_val = 5 [packed = true];
  repeated int32 int_val = 7 [packed = true];
}
message AttrValue {
  message ListValue {
    repeated bytes s = 2;
    repeated int64 i = 3 [packed = true];
    repeated float f = 4 [packed = true];
    repeated bool b = 5 [packed = true];
  }
  oneof value {
    bytes s = 2; int64 i = 3; float f = 4; bool b = 5; DataType type = 6; TensorShapeProto shape = 7;
    TensorProto tensor = 8; ListValue list = 1;
  }
}
message NodeDef { string name = 1; string op = 2; repeated string input = 3; string device = 4; map<string, AttrValue> attr = 5; }
message VersionDef { int32 producer = 1; int32 min_consumer = 2; }
message GraphDef { repeated NodeDef node = 1; VersionDef versions = 4; }
"""


def make_tf(folder, tmp):
    pb = compile_proto(TF_PROTO, "tf_subset", tmp)
    from google.protobuf import text_format
    hd = HEADS[0]
    n = per_cell(hd)
    lw, lb, cw, cb = head_weights(0, hd)
    kh, kw = hd["kernel"]

    def node(g, name, op, inputs=(), **attrs):
        nd = g.node.add(name=name, op=op)
        nd.input.extend(inputs)
        for k, v in attrs.items():
            nd.attr[k].CopyFrom(v)
        return nd

    def ints(*v):
        a = pb.AttrValue()
        a.list.i.extend(v)
        return a

    def tensor(values, dtype, shape=None):
        a = pb.AttrValue()
        a.tensor.dtype = dtype
        arr = np.asarray(values, np.float32 if dtype == pb.DT_FLOAT else np.int32)
        for d in (arr.shape if shape is None else shape):
            a.tensor.tensor_shape.dim.add(size=d)
        a.tensor.tensor_content = arr.tobytes()
        return a

    s_ = lambda v: pb.AttrValue(s=v.encode())
    t_float = pb.AttrValue(type=pb.DT_FLOAT)

    def graph(with_weights):
        g = pb.GraphDef()
        g.versions.producer = 27
        node(g, "image_tensor", "Placeholder", dtype=t_float)
        node(g, "FeatureExtractor/pool", "AvgPool", ["image_tensor"], T=t_float, ksize=ints(1, kh, kw, 1),
             strides=ints(1, hd["stride"], hd["stride"], 1), padding=s_("VALID"), data_format=s_("NHWC"))
        for pred, w, b in (("BoxEncodingPredictor", lw, lb), ("ClassPredictor", cw, cb)):
            base = "BoxPredictor_0/" + pred
            if with_weights:
                node(g, base + "/weights", "Const", dtype=t_float,
                     value=tensor(w.T.reshape(1, 1, 3, w.shape[0]), pb.DT_FLOAT))
                node(g, base + "/biases", "Const", dtype=t_float, value=tensor(b, pb.DT_FLOAT))
            node(g, base + "/Conv2D", "Conv2D", ["FeatureExtractor/pool", base + "/weights"], T=t_float,
                 strides=ints(1, 1, 1, 1), padding=s_("VALID"), data_format=s_("NHWC"), dilations=ints(1, 1, 1, 1))
            node(g, base + "/BiasAdd", "BiasAdd", [base + "/Conv2D", base + "/biases"], T=t_float, data_format=s_("NHWC"))
        if not with_weights:
            node(g, "BoxPredictor_0/BoxEncodingPredictor/Flatten", "Flatten", ["BoxPredictor_0/BoxEncodingPredictor/BiasAdd"])
            node(g, "BoxPredictor_0/ClassPredictor/Flatten", "Flatten", ["BoxPredictor_0/ClassPredictor/BiasAdd"])
            node(g, "ClassPredictor/reshape/shape", "Const", dtype=pb.AttrValue(type=pb.DT_INT32),
                 value=tensor([0, -1, C1], pb.DT_INT32))
            node(g, "ClassPredictor/reshape", "Reshape", ["BoxPredictor_0/ClassPredictor/Flatten", "ClassPredictor/reshape/shape"])
            node(g, "ClassPredictor/sigmoid", "Sigmoid", ["ClassPredictor/reshape"])
            node(g, "ClassPredictor/sigmoid/Flatten", "Flatten", ["ClassPredictor/sigmoid"])
            node(g, "PriorBox_0", "PriorBox", ["FeatureExtractor/pool", "image_tensor"],
                 min_size=pb.AttrValue(i=hd["min"]), max_size=pb.AttrValue(i=hd["max"]), flip=pb.AttrValue(b=True),
                 clip=pb.AttrValue(b=False), offset=pb.AttrValue(f=0.5), step=pb.AttrValue(f=float(hd["step"])),
                 aspect_ratio=tensor(hd["ars"], pb.DT_FLOAT),
                 variance=tensor([VARIANCES[0], VARIANCES[0], VARIANCES[1], VARIANCES[1]], pb.DT_FLOAT))
            node(g, "detection_out", "DetectionOutput",
                 ["BoxPredictor_0/BoxEncodingPredictor/Flatten", "ClassPredictor/sigmoid/Flatten", "PriorBox_0"],
                 num_classes=pb.AttrValue(i=C1), share_location=pb.AttrValue(b=True),
                 background_label_id=pb.AttrValue(i=0), nms_threshold=pb.AttrValue(f=NMS_THRESHOLD),
                 top_k=pb.AttrValue(i=100), code_type=s_("CENTER_SIZE"), keep_top_k=pb.AttrValue(i=100),
                 confidence_threshold=pb.AttrValue(f=0.01), loc_pred_transposed=pb.AttrValue(b=False))
        return g

    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "frozen_graph.pb"), "wb") as f:
        f.write(graph(True).SerializeToString(deterministic=True))
    with open(os.path.join(folder, "graph.pbtxt"), "w") as f:
        f.write(text_format.MessageToString(graph(False)))
    write_common(folder, ["model: frozen_graph.pb", "config: graph.pbtxt"])
    x = network_input(test_image())
    f = avg_pool(x.astype(np.float64), hd["kernel"], hd["stride"])[0]
    locs, confs = [], []
    for y in range(f.shape[1]):
        for xx in range(f.shape[2]):
            v = f[:, y, xx]
            locs.append((lw.astype(np.float64) @ v + lb).reshape(n, 4))
            confs.append((cw.astype(np.float64) @ v + cb).reshape(n, C1))
    loc = np.concatenate(locs)
    conf = 1.0 / (1.0 + np.exp(-np.concatenate(confs)))
    dets = decode_nms(loc, conf, priors_of([hd]), SCORE_THRESHOLD, NMS_THRESHOLD)
    write_expected(os.path.join(folder, "expected.txt"), dets, "TensorFlow DetectionOutput (sigmoid scores), %d priors" % len(loc))
    return dets


def make_bad_layout(folder):
    """An ONNX model with one output, a [1, 2, 2, 3] feature map: neither layout."""
    import torch
    os.makedirs(folder, exist_ok=True)
    net = torch.nn.Sequential(torch.nn.AvgPool2d(16), torch.nn.Conv2d(3, 2, 1)).eval()
    with torch.no_grad():
        net[1].weight.copy_(torch.arange(6, dtype=torch.float32).reshape(2, 3, 1, 1) * 0.1)
        net[1].bias.copy_(torch.tensor([0.5, -0.5]))
    torch.onnx.export(net, torch.zeros(1, 3, H, W), os.path.join(folder, "model.onnx"), input_names=["images"],
                      output_names=["features"], opset_version=11)
    return []


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--out", default=os.path.normpath(os.path.join(here, "..", "..", "tests", "data", "ssd")))
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        for name, fn in (("onnx_raw", lambda f: make_onnx(f)), ("caffe_do", lambda f: make_caffe(f, tmp)),
                         ("tf_do", lambda f: make_tf(f, tmp)), ("bad_layout", make_bad_layout)):
            dets = fn(os.path.join(args.out, name))
            print("%s: %d expected detections" % (name, len(dets)))


if __name__ == "__main__":
    main()
