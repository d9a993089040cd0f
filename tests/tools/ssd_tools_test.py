#!/usr/bin/python3
"""Test of tools/ssd: the prior rule of the model contract, the matching and the loss, and a short
training run (a few steps on a tiny VOC dataset written here) through export: OpenCV must load the
ONNX and agree with torch. Exits 77 (ctest's skip) when this Python has no torch or no cv2."""
from __future__ import annotations

import json
import os
import sys
import tempfile
import unittest

try:
    import cv2
    import numpy as np
    import torch
    import yaml
except ImportError as e:  # pragma: no cover
    print(f"skipped: {e}")
    sys.exit(77)

TOOLS = os.environ.get("PIPEKIT_SSD_TOOLS") or os.path.join(os.path.dirname(__file__), "..", "..", "tools", "ssd")
sys.path.insert(0, os.path.abspath(TOOLS))
import export  # noqa: E402
import ssd  # noqa: E402
import train  # noqa: E402
import voc  # noqa: E402

torch.set_num_threads(1)
cv2.setNumThreads(1)

SMALL = {
    "input_size": [96, 64],
    "roi": [8, 8, 144, 96],
    "arch": "lite",
    "priors": {"steps": [8, 16, 32], "feature_maps": [[12, 8], [6, 4], [3, 2]],
               "min_sizes": [[12], [24], [40]], "max_sizes": [[24], [40], [64]],
               "aspect_ratios": [[0.5], [0.5, 1 / 3], [0.5, 1 / 3]], "clip": False, "flip": False},
    "cross_class_nms_threshold": 0.5,
}


def write_dataset(root, n=6, prefix=""):
    """n 160x112 images, 2 classes: red squares and green tall rectangles on grey."""
    for d in ("Annotations", "JPEGImages", "ImageSets/Main"):
        os.makedirs(os.path.join(root, d), exist_ok=True)
    with open(os.path.join(root, "labels.txt"), "w") as f:
        f.write("red_box\ngreen_bar\n")
    rng = np.random.default_rng(0)
    names = []
    for i in range(n):
        img = np.full((112, 160, 3), 110, np.uint8)
        objs = []
        x = int(rng.integers(12, 60)); y = int(rng.integers(12, 50))
        img[y:y + 30, x:x + 30] = (30, 30, 220)
        objs.append(("red_box", x + 1, y + 1, x + 30, y + 30, 0))
        x = int(rng.integers(90, 130)); y = int(rng.integers(12, 40))
        img[y:y + 50, x:x + 16] = (40, 200, 40)
        objs.append(("green_bar", x + 1, y + 1, x + 16, y + 50, i % 3 == 0))
        name = f"{prefix}{i:06d}"
        cv2.imwrite(os.path.join(root, "JPEGImages", name + ".jpg"), img)
        with open(os.path.join(root, "Annotations", name + ".xml"), "w") as f:
            f.write(f"<annotation><filename>{name}.jpg</filename><size><width>160</width><height>112</height>"
                    "<depth>3</depth></size>")
            for c, x1, y1, x2, y2, diff in objs:
                f.write(f"<object><name>{c}</name><difficult>{int(diff)}</difficult><bndbox><xmin>{x1}</xmin>"
                        f"<ymin>{y1}</ymin><xmax>{x2}</xmax><ymax>{y2}</ymax></bndbox></object>")
            f.write("</annotation>")
        names.append(name)
    with open(os.path.join(root, "ImageSets/Main/train.txt"), "w") as f:
        f.write("\n".join(names) + "\n")


class Priors(unittest.TestCase):
    def test_order_and_values_follow_the_contract(self):
        cfg = ssd.PriorConfig(steps=[8], feature_maps=[[2, 1]], min_sizes=[[8]], max_sizes=[[32]],
                              aspect_ratios=[[4]])
        p = ssd.make_priors(cfg, (16, 8))
        self.assertEqual(p.shape, (2 * 4, 4))  # 2 cells x (square, sqrt(s*max) square, 2 for ar 4)
        W, H = 16, 8
        # Cell (x 0, y 0): centre (4/16, 4/8); the s x s square, the 16 x 16 square, 16 x 4, 4 x 16.
        np.testing.assert_allclose(p[0], [4 / W, 4 / H, 8 / W, 8 / H], atol=1e-7)
        np.testing.assert_allclose(p[1], [4 / W, 4 / H, 16 / W, 16 / H], atol=1e-7)
        np.testing.assert_allclose(p[2], [4 / W, 4 / H, 16 / W, 4 / H], atol=1e-7)
        np.testing.assert_allclose(p[3], [4 / W, 4 / H, 4 / W, 16 / H], atol=1e-7)
        # Next cell along x.
        np.testing.assert_allclose(p[4], [12 / W, 4 / H, 8 / W, 8 / H], atol=1e-7)

    def test_without_flip_each_aspect_ratio_gives_one_prior_of_that_width_over_height(self):
        cfg = ssd.PriorConfig(steps=[8], feature_maps=[[2, 1]], min_sizes=[[8]], max_sizes=[[32]],
                              aspect_ratios=[[0.25, 4]], flip=False)
        self.assertEqual(cfg.priors_per_cell(0), 4)
        p = ssd.make_priors(cfg, (16, 8))
        self.assertEqual(p.shape, (2 * 4, 4))
        W, H = 16, 8
        np.testing.assert_allclose(p[2], [4 / W, 4 / H, 4 / W, 16 / H], atol=1e-7)   # tall: w/h = 1/4
        np.testing.assert_allclose(p[3], [4 / W, 4 / H, 16 / W, 4 / H], atol=1e-7)   # wide: w/h = 4
        np.testing.assert_allclose(p[4], [12 / W, 4 / H, 8 / W, 8 / H], atol=1e-7)
        self.assertEqual(cfg.to_dict()["flip"], False)
        with self.assertRaisesRegex(ValueError, r"head 0: aspect ratios must be > 0"):
            ssd.PriorConfig(steps=[8], feature_maps=[[2, 1]], min_sizes=[[8]], max_sizes=None,
                            aspect_ratios=[[0]]).validate((16, 8))

    def test_coverage_counts_the_boxes_whose_best_prior_is_below_the_match_threshold(self):
        priors = torch.tensor([[0.5, 0.5, 0.5, 0.5]])              # corners 0.25 ... 0.75
        boxes = torch.tensor([[0.25, 0.25, 0.75, 0.75],            # IoU 1
                              [0.25, 0.25, 0.50, 0.75],            # 0.5: matched
                              [0.25, 0.25, 0.45, 0.75]])           # 0.4: its best prior only
        cov = ssd.prior_coverage(boxes, priors)
        self.assertEqual(cov, {"boxes": 3, "best_iou_median": 0.5, "below_match": 1, "below_match_plus_0.05": 2})
        self.assertEqual(ssd.prior_coverage(torch.zeros(0, 4), priors), {"boxes": 0})
        # Many boxes (computed in chunks, not all against all at once) give what one pass gives.
        g = torch.rand(1000, 2) * 0.6
        many = torch.cat([g, g + 0.05 + torch.rand(1000, 2) * 0.3], 1)
        grid = torch.tensor([[x, y, w, w * 2] for x in (0.2, 0.5, 0.8) for y in (0.3, 0.7) for w in (0.1, 0.2)])
        best = ssd.box_iou(many, ssd.center_to_corners(grid)).max(1).values
        cov = ssd.prior_coverage(many, grid)
        self.assertEqual(cov["boxes"], 1000)
        self.assertEqual(cov["below_match"], int((best < 0.5).sum()))
        self.assertEqual(cov["below_match_plus_0.05"], int((best < 0.55).sum()))
        self.assertAlmostEqual(cov["best_iou_median"], float(best.median()), places=3)

    def test_the_tall_prior_layout_fits_the_shipped_input(self):
        with open(os.path.join(os.path.dirname(train.__file__), "priors_tall.json")) as f:
            cfg = ssd.PriorConfig(**json.load(f)["priors"])
        cfg.validate(train.DEFAULTS["input_size"])
        self.assertEqual([cfg.priors_per_cell(k) for k in range(3)], [8, 8, 4])
        self.assertEqual(len(ssd.make_priors(cfg, train.DEFAULTS["input_size"])), 15744)

    def test_the_default_layout_is_the_shipped_models(self):
        # train.DEFAULTS is models/tabletop20_ssd's configuration: its priors are the 8,448 rows of the
        # model's loc output, and the thresholds are what its detector.yaml gives the node.
        cfg = ssd.PriorConfig(**train.DEFAULTS["priors"])
        cfg.validate(train.DEFAULTS["input_size"])
        self.assertEqual([cfg.priors_per_cell(k) for k in range(3)], [3, 8, 8])
        self.assertEqual(len(ssd.make_priors(cfg, train.DEFAULTS["input_size"])), 8448)
        shipped = os.path.join(os.path.dirname(train.__file__), "..", "..", "models", "tabletop20_ssd", "detector.yaml")
        with open(shipped) as f:
            det = yaml.safe_load(f)
        for k in ("input_size", "roi", "variances", "score_threshold", "nms_threshold", "top_k",
                  "cross_class_nms_threshold"):
            self.assertEqual(det[k], train.DEFAULTS[k], k)
        for k, v in det["priors"].items():
            self.assertEqual(v, train.DEFAULTS["priors"][k], k)

    def test_the_previous_models_layout_is_kept(self):
        with open(os.path.join(os.path.dirname(train.__file__), "priors_d.json")) as f:
            over = json.load(f)
        self.assertEqual(set(over) - set(train.DEFAULTS), set())  # make_config takes every key
        cfg = ssd.PriorConfig(**over["priors"])
        cfg.validate(train.DEFAULTS["input_size"])
        self.assertEqual([cfg.priors_per_cell(k) for k in range(3)], [4, 6, 6])
        self.assertEqual(len(ssd.make_priors(cfg, train.DEFAULTS["input_size"])), 9024)

    def test_feature_maps_must_match_the_input(self):
        cfg = ssd.PriorConfig(**SMALL["priors"])
        cfg.validate((96, 64))
        with self.assertRaisesRegex(ValueError, r"head 0: feature map 12x8 does not match input 104x64 at step 8"):
            cfg.validate((104, 64))


class Loss(unittest.TestCase):
    def test_a_relative_threshold_keeps_only_the_priors_near_the_best_fit(self):
        priors = torch.tensor([[0.5, 0.5, 0.5, 0.5],      # the box itself: IoU 1
                               [0.5, 0.5, 0.4, 0.6],      # 0.69
                               [0.45, 0.5, 0.5, 0.5],     # 0.82
                               [0.9, 0.9, 0.1, 0.1]])     # 0
        gt = torch.tensor([[0.25, 0.25, 0.75, 0.75]])
        _, plain = ssd.match(gt, torch.tensor([2]), priors, [0.1, 0.2])
        self.assertEqual(plain.tolist(), [2, 2, 2, 0])
        _, rel = ssd.match(gt, torch.tensor([2]), priors, [0.1, 0.2], relative=0.8)
        self.assertEqual(rel.tolist(), [2, 0, 2, 0])          # 0.69 < 0.8 x 1.0: background now
        # Without the exact prior the best is 0.82: the threshold 0.66 keeps the 0.69 prior too.
        _, loose = ssd.match(gt, torch.tensor([2]), priors[1:], [0.1, 0.2], relative=0.8)
        self.assertEqual(loose.tolist(), [2, 2, 0])
        # Never below SSD's 0.5: best 0.6 gives 0.5, not 0.8 x 0.6 = 0.48, so a 0.49 prior stays out.
        inside = torch.tensor([[0.5, 0.5, 0.5, 0.3], [0.5, 0.5, 0.5, 0.245]])   # IoU 0.6 and 0.49
        _, low = ssd.match(gt, torch.tensor([2]), inside, [0.1, 0.2], relative=0.8)
        self.assertEqual(low.tolist(), [2, 0])

    def test_matching_and_hard_negative_mining(self):
        cfg = ssd.PriorConfig(**SMALL["priors"])
        priors = torch.from_numpy(ssd.make_priors(cfg, (96, 64)))
        gt = torch.tensor([[0.1, 0.1, 0.35, 0.45], [0.6, 0.2, 0.8, 0.9]])
        loc_t, conf_t = ssd.match(gt, torch.tensor([1, -1]), priors, [0.1, 0.2])
        iou = ssd.box_iou(gt, ssd.center_to_corners(priors))
        # Every prior with IoU >= 0.5 is matched; each box has at least its best prior.
        self.assertTrue(bool((conf_t[iou[0] >= 0.5] == 1).all()))
        self.assertEqual(int(conf_t[iou[0].argmax()]), 1)
        self.assertEqual(int(conf_t[iou[1].argmax()]), -1)  # difficult: ignored
        # Encoding inverts decoding.
        pos = conf_t == 1
        dec = ssd.decode(loc_t[pos], priors[pos], [0.1, 0.2])
        np.testing.assert_allclose(dec.numpy(), gt[0].expand_as(dec).numpy(), atol=1e-5)
        # 3 negatives per positive enter the confidence loss.
        n_pos = int(pos.sum())
        conf_p = torch.zeros(1, priors.shape[0], 3, requires_grad=True)
        loc_p = torch.zeros(1, priors.shape[0], 4)
        ll, lc = ssd.MultiBoxLoss()(loc_p, conf_p, loc_t[None], conf_t[None])
        lc.backward()
        used = (conf_p.grad.abs().sum(-1) > 0).sum().item()
        self.assertEqual(used, 4 * n_pos)


class FixedDraws:
    """Stands in for a numpy Generator: uniform(lo, hi) returns lo + f (hi - lo) for the next f."""

    def __init__(self, *fractions):
        self.fractions = list(fractions)

    def uniform(self, lo, hi):
        return lo + self.fractions.pop(0) * (hi - lo)


def table_with(rects, size=(100, 80)):
    """A flat table-coloured image with solid rectangles (x1, y1, x2, y2, colour) on it."""
    W, H = size
    img = np.full((H, W, 3), (200, 180, 150), np.uint8)
    for x1, y1, x2, y2, colour in rects:
        img[y1:y2, x1:x2] = colour
    return img


class Occlusion(unittest.TestCase):
    W, H = 100, 80

    def norm(self, x1, y1, x2, y2):
        return np.array([x1 / self.W, y1 / self.H, x2 / self.W, y2 / self.H], np.float32)

    def test_the_object_mask_is_what_differs_from_around_the_box(self):
        # An L-shaped object in the box 10..20 x 5..15, its edges on all four sides of the box.
        img = table_with([(10, 5, 20, 10, (20, 30, 40)), (10, 10, 14, 15, (20, 30, 40))])
        mask = train.object_mask(img, 10, 5, 20, 15)
        self.assertEqual(mask.shape, (10, 10))
        self.assertEqual(int(mask.sum()), 50 + 20)
        self.assertTrue(mask[:5].all() and mask[5:, :4].all() and not mask[5:, 4:].any())

    def test_a_pasted_object_trims_the_hidden_rows_and_is_a_new_box(self):
        # Target 20..40 x 10..50 (40 rows); donor object 30 x 20 px, pasted at x 15 ... 45 and from
        # y 40 down: it hides the last 10 rows across the target's whole width.
        img = table_with([(20, 10, 40, 50, (0, 0, 255))])
        donor = table_with([(50, 30, 80, 50, (0, 255, 0))])
        boxes = np.stack([self.norm(20, 10, 40, 50)])
        labels = np.array([3])
        rng = FixedDraws(16 / 35, 10 / 12)  # left edge at x = 15 (of -1 ... 34), top at y = 40 (of 30 ... 42)
        out, b, lab = train.paste_occluder(img, boxes, labels, donor, self.norm(50, 30, 80, 50), 5, 0, rng)
        np.testing.assert_array_equal(out[40:50, 15:45], donor[30:40, 50:80])
        np.testing.assert_array_equal(out[10:40, 20:40], img[10:40, 20:40])
        self.assertEqual(lab.tolist(), [3, 5])
        np.testing.assert_allclose(b[0] * [self.W, self.H, self.W, self.H], [20, 10, 40, 40], atol=1e-4)
        np.testing.assert_allclose(b[1] * [self.W, self.H, self.W, self.H], [15, 40, 45, 60], atol=1e-4)

    def test_an_object_hidden_more_than_half_is_ignored_not_taught_as_background(self):
        img = table_with([(20, 10, 40, 50, (0, 0, 255))])
        donor = table_with([(10, 10, 50, 60, (0, 255, 0))])  # 40 x 50 px: wider than the target
        boxes = np.stack([self.norm(20, 10, 40, 50)])
        rng = FixedDraws(0.5, 18 / 42)  # top edge at y = 18 (of 0 ... 42): 32 of 40 rows hidden
        _, b, lab = train.paste_occluder(img, boxes, np.array([3]), donor, self.norm(10, 10, 50, 60), 5, 0, rng)
        self.assertEqual(lab.tolist(), [-1, 5])

    def test_a_donor_box_without_an_object_changes_nothing(self):
        img = table_with([(20, 10, 40, 50, (0, 0, 255))])
        donor = table_with([])
        boxes = np.stack([self.norm(20, 10, 40, 50)])
        out, b, lab = train.paste_occluder(img, boxes, np.array([3]), donor, self.norm(50, 30, 80, 50), 5, 0,
                                           FixedDraws(0.5, 0.5))
        self.assertIs(out, img)
        self.assertEqual(lab.tolist(), [3])

    def test_bad_options_are_refused(self):
        with tempfile.TemporaryDirectory() as tmp:
            data = os.path.join(tmp, "voc")
            write_dataset(data, n=1)
            with self.assertRaisesRegex(train.ConfigError, r"--occlude must be a probability, 0 ... 1 \(got 1.5\)"):
                train.train(train.parse_args(["--data", data, "--out", tmp, "--occlude", "1.5"]), lambda s: None)
            with self.assertRaisesRegex(train.ConfigError, r"--match-relative must be in 0 ... 1 .*got -0.8\)"):
                train.train(train.parse_args(["--data", data, "--out", tmp, "--match-relative", "-0.8"]),
                            lambda s: None)
            with self.assertRaisesRegex(train.ConfigError, r"--init: .*nope.pt does not exist"):
                train.train(train.parse_args(["--data", data, "--out", tmp, "--init", os.path.join(tmp, "nope.pt")]),
                            lambda s: None)
            ck = os.path.join(tmp, "base.pt")
            with self.assertRaisesRegex(train.ConfigError, r"--resume continues .* give one of them"):
                train.train(train.parse_args(["--data", data, "--out", tmp, "--resume", "--init", ck]), lambda s: None)
            with self.assertRaisesRegex(train.ConfigError, r"^--roi, --arch: with --init the model is the checkpoint's"):
                train.train(train.parse_args(["--data", data, "--out", tmp, "--init", ck, "--arch", "lite",
                                              "--roi", "0", "0", "0", "0"]), lambda s: None)


class AddData(unittest.TestCase):
    def test_a_second_folder_adds_its_images_and_refuses_clashes(self):
        with tempfile.TemporaryDirectory() as tmp:
            a, b = os.path.join(tmp, "a"), os.path.join(tmp, "b")
            write_dataset(a, n=3)
            write_dataset(b, n=2, prefix="s2_")
            ds = voc.VocDataset(a, "train")
            ds.extend(voc.VocDataset(b, "train"))
            self.assertEqual(len(ds), 5)
            self.assertEqual(ds.split, "train+train")
            self.assertEqual(ds.image_path(4), os.path.join(b, "JPEGImages", "s2_000001.jpg"))
            self.assertEqual(ds.read_image(4).shape, (112, 160, 3))
            ds.keep_first(4)  # --limit
            self.assertEqual((len(ds.names), len(ds.samples), len(ds.image_paths)), (4, 4, 4))
            self.assertEqual(ds.image_path(3), os.path.join(b, "JPEGImages", "s2_000000.jpg"))
            with self.assertRaisesRegex(voc.DatasetError, r"image '000000' is also in .*3 names in both"):
                voc.VocDataset(a, "train").extend(voc.VocDataset(a, "train"))
            with open(os.path.join(b, "labels.txt"), "w") as f:
                f.write("green_bar\nred_box\n")
            with self.assertRaisesRegex(voc.DatasetError, r"labels.txt lists \['green_bar', 'red_box'\]"):
                voc.VocDataset(a, "train").extend(voc.VocDataset(b, "train"))


class TrainAndExport(unittest.TestCase):
    def test_short_run_writes_a_model_opencv_runs_like_torch(self):
        with tempfile.TemporaryDirectory() as tmp:
            data = os.path.join(tmp, "voc")
            write_dataset(data)
            cfg_path = os.path.join(tmp, "small.json")
            with open(cfg_path, "w") as f:
                json.dump(SMALL, f)
            out = os.path.join(tmp, "model")
            rc = train.main(["--data", data, "--out", out, "--config", cfg_path, "--max-steps", "4", "--batch", "3",
                             "--warmup-steps", "2", "--threads", "1", "--cache-dir", os.path.join(tmp, "cache")])
            self.assertEqual(rc, 0)
            for f in ("model.onnx", "labels.txt", "detector.yaml", "checkpoint.pt", "training.json"):
                self.assertTrue(os.path.isfile(os.path.join(out, f)), f)
            with open(os.path.join(out, "labels.txt")) as f:
                self.assertEqual(f.read(), "red_box\ngreen_bar\n")
            with open(os.path.join(out, "detector.yaml")) as f:
                det = yaml.safe_load(f)
            self.assertEqual(det["model"], "model.onnx")
            self.assertEqual(det["input_size"], [96, 64])
            self.assertEqual(det["roi"], [8, 8, 144, 96])
            self.assertEqual(det["priors"]["feature_maps"], [[12, 8], [6, 4], [3, 2]])
            self.assertEqual(det["variances"], [0.1, 0.2])
            self.assertIs(det["priors"]["flip"], False)   # tall priors only, as the shipped model
            self.assertEqual(det["cross_class_nms_threshold"], 0.5)
            with open(os.path.join(out, "training.json")) as f:
                cov = json.load(f)["prior_coverage"]
            self.assertEqual(cov["boxes"], 10)             # 6 images x 2 boxes, 2 of them difficult
            self.assertGreaterEqual(cov["below_match_plus_0.05"], cov["below_match"])
            self.assertTrue(det["swap_rb"])
            # OpenCV runs the exported model on a real pre-processed image like torch does.
            net = cv2.dnn.readNetFromONNX(os.path.join(out, "model.onnx"))
            pre = voc.Preprocess(tuple(det["input_size"]), tuple(det["roi"]), det["swap_rb"], tuple(det["mean"]),
                                 det["scale"])
            img = cv2.imread(os.path.join(data, "JPEGImages", "000001.jpg"))
            blob = pre.blob(img)
            net.setInput(blob)
            loc, conf = net.forward(["loc", "conf"])
            P = len(ssd.make_priors(train.prior_config(det | {"priors": det["priors"]}), (96, 64)))
            self.assertEqual(loc.shape, (1, P, 4))
            self.assertEqual(conf.shape, (1, P, 3))
            np.testing.assert_allclose(conf.sum(-1), 1.0, atol=1e-5)
            model, _ = train.load_checkpoint(os.path.join(out, "checkpoint.pt"))
            model.softmax = True
            with torch.no_grad():
                tl, tc = model(torch.from_numpy(blob))
            self.assertLess(float(np.abs(tl.numpy() - loc).max()), 1e-4)
            self.assertLess(float(np.abs(tc.numpy() - conf).max()), 1e-4)

    def test_untrained_model_exports(self):
        # A fresh model has many equal initialisers (zero biases, identical folded BatchNorms): the
        # exporter must not turn them into Identity nodes, which OpenCV 4.6 rejects. Both three-head
        # backbones: the shipped one and its deeper variant.
        for arch in ("lite", "lite3"):
            with self.subTest(arch=arch):
                cfg = json.loads(json.dumps(train.DEFAULTS)) | SMALL | {"classes": ["a", "b"], "arch": arch}
                model = train.build_model(cfg)
                with tempfile.TemporaryDirectory() as tmp:
                    worst = export.export_onnx(model, (96, 64), os.path.join(tmp, "m.onnx"), log=lambda s: None)
                    self.assertLess(worst, 1e-4)
                    cv2.dnn.readNetFromONNX(os.path.join(tmp, "m.onnx"))

    def test_errors_name_the_problem(self):
        with tempfile.TemporaryDirectory() as tmp:
            with self.assertRaisesRegex(voc.DatasetError, r"no such split list \(split 'val'\)"):
                data = os.path.join(tmp, "voc")
                write_dataset(data, n=1)
                voc.VocDataset(data, "val")
            with open(os.path.join(data, "Annotations", "000000.xml"), "w") as f:
                f.write("<annotation><size><width>160</width><height>112</height></size><object><name>cat</name>"
                        "<bndbox><xmin>1</xmin><ymin>1</ymin><xmax>5</xmax><ymax>5</ymax></bndbox></object></annotation>")
            with self.assertRaisesRegex(voc.DatasetError, r"000000.xml: object 0 has class 'cat', which labels.txt"):
                voc.VocDataset(data, "train")
            bad = dict(SMALL, arch="nope")
            with self.assertRaisesRegex(train.ConfigError, r"unknown arch 'nope'"):
                train.build_model(dict(train.DEFAULTS, **bad, classes=["a"]))


if __name__ == "__main__":
    unittest.main()
