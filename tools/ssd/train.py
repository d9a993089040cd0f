#!/usr/bin/python3
"""Trains the SSD detector on a Pascal VOC dataset and writes a model folder for `ssd_detector`.

    /usr/bin/python3 tools/ssd/train.py --data datasets/sim_voc/VOCdevkit/VOC2007 --out /tmp/ssd \\
        --epochs 12 --batch 16

Writes <out>/checkpoint.pt after every epoch (and resumes from it with --resume), then
<out>/model.onnx, <out>/labels.txt and <out>/detector.yaml. See docs/training.md.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import random
import sys
import time

# OpenMP's default spin-waiting makes a 2-thread run several times slower than a 1-thread one when the
# cores are shared with other work; sleeping waits cost nothing on an idle machine.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

import numpy as np  # noqa: E402
import torch  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ssd  # noqa: E402
import voc  # noqa: E402


class ConfigError(RuntimeError):
    pass


# The model the repository ships (models/tabletop20_ssd): the pick area of the simulated cell's colour
# image (the dataset's box extents x 653...1278, y 294...699 plus a margin of 53...82 px) at half scale.
DEFAULTS = {
    "input_size": [384, 256],
    "roi": [592, 240, 768, 512],
    "swap_rb": True,
    "mean": [127.5, 127.5, 127.5],
    "scale": 1.0 / 127.5,
    "arch": "lite",
    # Fitted to the dataset's boxes (docs/training.md, "Priors fitted to the boxes"): upright only,
    # aspect ratios as width / height. The layout of the model shipped before is priors_d.json.
    "priors": {
        "steps": [8, 16, 32],
        "feature_maps": [[48, 32], [24, 16], [12, 8]],
        "min_sizes": [[24], [40, 56], [80, 112]],
        "max_sizes": [[40], [56, 80], [112, 160]],
        "aspect_ratios": [[0.5], [0.5, 1 / 3], [0.5, 1 / 3]],
        "clip": False,
        "flip": False,
    },
    "variances": [0.1, 0.2],
    "score_threshold": 0.3,
    "nms_threshold": 0.45,
    "top_k": 200,
    # ssd_detector's step across classes after the per-class NMS (docs/detector.md); 1: off.
    "cross_class_nms_threshold": 0.6,
}


def prior_config(cfg) -> ssd.PriorConfig:
    p = cfg["priors"]
    return ssd.PriorConfig(p["steps"], p["feature_maps"], p["min_sizes"], p.get("max_sizes"),
                           p["aspect_ratios"], p.get("clip", False), p.get("flip", True))


def build_model(cfg) -> ssd.SSD:
    pc = prior_config(cfg)
    try:
        pc.validate(cfg["input_size"])
    except ValueError as e:
        raise ConfigError(str(e)) from None
    n_heads = len(pc.steps)
    if cfg["arch"] not in ssd.ARCHS:
        raise ConfigError(f"unknown arch '{cfg['arch']}' (known: {', '.join(ssd.ARCHS)})")
    stages = ssd.ARCHS[cfg["arch"]]
    strides = []
    s = 1
    for st in stages:
        for _, _, stride in st:
            s *= stride
        strides.append(s)
    if strides[-n_heads:] != list(pc.steps):
        raise ConfigError(f"priors.steps {pc.steps} do not match the strides {strides[-n_heads:]} of the last "
                          f"{n_heads} stages of arch '{cfg['arch']}'")
    return ssd.SSD(len(cfg["classes"]), [pc.priors_per_cell(k) for k in range(n_heads)], cfg["arch"])


def preprocess_of(cfg) -> voc.Preprocess:
    return voc.Preprocess(tuple(cfg["input_size"]), tuple(cfg["roi"]) if cfg["roi"] else None,
                          cfg["swap_rb"], tuple(cfg["mean"]), cfg["scale"])


# ------------------------------------------------------------------------------------ progress

class Progress:
    """A progress bar with the loss on a terminal; plain lines (every `every` steps) otherwise."""

    def __init__(self, total: int, every: int = 50, stream=sys.stderr):
        self.total = total
        self.every = every
        self.stream = stream
        self.tty = stream.isatty()
        self.t0 = time.time()
        self.n = 0

    def update(self, n: int, text: str):
        self.n = n
        el = time.time() - self.t0
        eta = el / max(n, 1) * (self.total - n)
        if self.tty:
            w = 30
            fill = int(w * n / self.total)
            self.stream.write(f"\r[{'#' * fill}{'.' * (w - fill)}] {n}/{self.total} {text} "
                              f"{fmt_time(el)}<{fmt_time(eta)}  ")
            self.stream.flush()
        elif n % self.every == 0 or n == self.total:
            self.stream.write(f"step {n}/{self.total} {text} elapsed {fmt_time(el)} eta {fmt_time(eta)}\n")
            self.stream.flush()

    def close(self):
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()


def fmt_time(s: float) -> str:
    s = int(s)
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"


# ------------------------------------------------------------------------------------ data

def object_mask(image: np.ndarray, x1: int, y1: int, x2: int, y2: int, ring: int = 3,
                threshold: float = 40.0) -> np.ndarray:
    """Pixels of the box [x1, x2) x [y1, y2) of `image` that are the object, not the table behind it:
    those further (sum of absolute channel differences) than `threshold` from the median colour of a
    `ring`-pixel band just outside the box. A dataset box is the tight extent of the object's visible
    pixels, so the band is what surrounds the object; the simulated table is one flat colour, so this
    is the object's silhouette to within a pixel or two."""
    H, W = image.shape[:2]
    X1, Y1, X2, Y2 = max(x1 - ring, 0), max(y1 - ring, 0), min(x2 + ring, W), min(y2 + ring, H)
    band = np.ones((Y2 - Y1, X2 - X1), bool)
    band[y1 - Y1:y2 - Y1, x1 - X1:x2 - X1] = False
    if x2 - x1 < 3 or y2 - y1 < 3 or not band.any():
        return np.zeros((max(y2 - y1, 0), max(x2 - x1, 0)), bool)
    background = np.median(image[Y1:Y2, X1:X2][band].astype(np.int32), axis=0)
    return np.abs(image[y1:y2, x1:x2].astype(np.int32) - background).sum(axis=2) > threshold


def paste_occluder(img: np.ndarray, boxes: np.ndarray, labels: np.ndarray, donor: np.ndarray,
                   donor_box: np.ndarray, donor_label: int, target: int, rng: np.random.Generator,
                   min_visible: float = 0.5):
    """Occlusion augmentation: pastes the object in `donor_box` of image `donor` (its silhouette,
    object_mask) over part of box `target` of `img`, as an object standing in front of it would hide
    it from the camera above: its lower part, or one side. Boxes are normalised [x1, y1, x2, y2];
    images HxWx3 uint8 of one size. Returns the new image, boxes and labels:
    - every box loses the rows and columns the paste hides across (almost) its whole width or height,
      as the dataset's boxes are the extents of the visible pixels;
    - a box less than `min_visible` visible (by area of the paste inside it) gets label -1: its
      matched priors are ignored, as the dataset's difficult boxes are;
    - the pasted object is a new box of `donor_label` (-1 when mostly off the image).
    Returns the inputs unchanged when the donor has no silhouette to paste."""
    H, W = img.shape[:2]
    dx1, dy1, dx2, dy2 = (np.round(donor_box * [W, H, W, H])).astype(int)
    dx1, dy1, dx2, dy2 = max(dx1, 0), max(dy1, 0), min(dx2, W), min(dy2, H)
    crop = donor[dy1:dy2, dx1:dx2]
    mask = object_mask(donor, dx1, dy1, dx2, dy2)
    if mask.sum() < 0.2 * mask.size or mask.size == 0:
        return img, boxes, labels
    ch, cw = mask.shape
    tx1, ty1, tx2, ty2 = boxes[target] * [W, H, W, H]
    tw, th = tx2 - tx1, ty2 - ty1
    # Standing in front of the target, the occluder's foot is lower in the image than the target's:
    # its bottom edge at or below the target's, its top edge anywhere from there up to 20 % below the
    # target's top (a short object hides the target's lower part, a tall one a whole side). Its left
    # edge lets it overlap the target by 30 ... 100 % of the narrower width.
    px = int(round(rng.uniform(tx1 - 0.7 * cw, tx2 - 0.3 * min(cw, tw))))
    lowest = ty1 + 0.8 * th
    py = int(round(rng.uniform(min(ty2 - ch, lowest), lowest)))
    x0, y0 = max(px, 0), max(py, 0)
    x1, y1 = min(px + cw, W), min(py + ch, H)
    if x1 <= x0 or y1 <= y0:
        return img, boxes, labels
    sub = mask[y0 - py:y1 - py, x0 - px:x1 - px]
    covered = np.zeros((H, W), bool)
    covered[y0:y1, x0:x1] = sub
    out = img.copy()
    out[covered] = crop[y0 - py:y1 - py, x0 - px:x1 - px][sub]

    new_boxes, new_labels = [], []
    for b, lab in zip(boxes, labels):
        bx1, by1, bx2, by2 = np.clip(np.round(b * [W, H, W, H]).astype(int), 0, [W, H, W, H])
        region = covered[by1:by2, bx1:bx2]
        if region.size == 0:
            new_boxes.append(b)
            new_labels.append(lab)
            continue
        seen_rows = np.flatnonzero(region.mean(axis=1) < 0.9)   # rows with something left in view
        seen_cols = np.flatnonzero(region.mean(axis=0) < 0.9)
        visible = 1.0 - region.mean()
        if len(seen_rows) == 0 or len(seen_cols) == 0 or visible < min_visible:
            new_boxes.append(b)
            new_labels.append(-1 if lab != 0 else lab)
            continue
        nb = np.array([bx1 + seen_cols[0], by1 + seen_rows[0], bx1 + seen_cols[-1] + 1,
                       by1 + seen_rows[-1] + 1], np.float32) / [W, H, W, H]
        new_boxes.append(nb.astype(np.float32))
        new_labels.append(lab)
    ys, xs = np.nonzero(covered)
    pasted = np.array([xs.min(), ys.min(), xs.max() + 1, ys.max() + 1], np.float32) / [W, H, W, H]
    inside = covered.sum() / mask.sum()
    new_boxes.append(pasted.astype(np.float32))
    new_labels.append(donor_label if inside >= min_visible else -1)
    return out, np.asarray(new_boxes, np.float32).reshape(-1, 4), np.asarray(new_labels, labels.dtype)


class TrainData:
    """The split's images (uint8, network size and channel order) with their boxes in normalised
    network-input coordinates; per batch, occlusion by an object pasted from another image
    (paste_occluder, with probability `occlude`), random translation and photometric jitter."""

    def __init__(self, ds: voc.VocDataset, images: np.ndarray, pre: voc.Preprocess, priors: torch.Tensor,
                 variances, max_shift_px: int, jitter: float, seed: int, occlude: float = 0.0,
                 match_relative: float = 0.0):
        self.images = images
        self.occlude = occlude
        self.pre = pre
        self.priors = priors
        self.variances = variances
        self.match_relative = match_relative
        self.max_shift = max_shift_px
        self.jitter = jitter
        self.rng = np.random.default_rng(seed)
        W, H = pre.input_size
        self.boxes, self.labels = [], []
        for s in ds.samples:
            b = pre.boxes_to_net(s.boxes, s.width, s.height) if len(s.boxes) else np.zeros((0, 4), np.float32)
            b[:, [0, 2]] /= W
            b[:, [1, 3]] /= H
            lab = s.labels.copy()
            lab[s.difficult] = -1          # difficult: matched priors are ignored in the loss
            self.boxes.append(b)
            self.labels.append(lab)
        self.loc_t = self.conf_t = None
        if max_shift_px == 0 and occlude == 0:
            # Without translation the targets never change: match once.
            P = priors.shape[0]
            self.loc_t = torch.empty(len(self.boxes), P, 4)
            self.conf_t = torch.empty(len(self.boxes), P, dtype=torch.int8)
            for i, (b, lab) in enumerate(zip(self.boxes, self.labels)):
                lt, ct = ssd.match(torch.from_numpy(b), torch.from_numpy(lab), priors, variances,
                                   relative=match_relative)
                self.loc_t[i] = lt
                self.conf_t[i] = ct.to(torch.int8)

    def __len__(self):
        return len(self.images)

    def prior_coverage(self) -> dict:
        """ssd.prior_coverage of the split's boxes that are not difficult, as they lie (no translation)."""
        boxes = [b[lab > 0] for b, lab in zip(self.boxes, self.labels)]
        g = torch.from_numpy(np.concatenate(boxes)) if boxes else torch.zeros(0, 4)
        return ssd.prior_coverage(g, self.priors)

    def batch(self, idx, augment=True):
        W, H = self.pre.input_size
        imgs = self.images[idx]
        if self.loc_t is not None:
            return self._finish(imgs, self.loc_t[idx], self.conf_t[idx].long(), augment)
        out = np.empty_like(imgs)
        loc_t, conf_t = [], []
        for j, i in enumerate(idx):
            img = imgs[j]
            b = self.boxes[i].copy()
            lab = self.labels[i]
            if augment and self.occlude > 0 and self.rng.random() < self.occlude:
                img, b, lab = self._occlude(img, b, lab)
            if augment and self.max_shift > 0:
                dx, dy = self.rng.integers(-self.max_shift, self.max_shift + 1, size=2)
                canvas = np.full_like(img, 127)
                xs0, xs1 = max(0, -dx), min(W, W - dx)
                ys0, ys1 = max(0, -dy), min(H, H - dy)
                canvas[ys0 + dy:ys1 + dy, xs0 + dx:xs1 + dx] = img[ys0:ys1, xs0:xs1]
                img = canvas
                b[:, [0, 2]] += dx / W
                b[:, [1, 3]] += dy / H
                area0 = (b[:, 2] - b[:, 0]) * (b[:, 3] - b[:, 1])
                b = np.clip(b, 0.0, 1.0)
                area1 = (b[:, 2] - b[:, 0]) * (b[:, 3] - b[:, 1])
                keep = area1 >= 0.5 * area0
                lab = np.where(keep, lab, -1)  # mostly pushed out: ignore rather than teach either way
                ok = area1 > 0
                b, lab = b[ok], lab[ok]
            out[j] = img
            lt, ct = ssd.match(torch.from_numpy(b), torch.from_numpy(lab), self.priors, self.variances,
                               relative=self.match_relative)
            loc_t.append(lt)
            conf_t.append(ct)
        return self._finish(out, torch.stack(loc_t), torch.stack(conf_t), augment)

    def _occlude(self, img, b, lab):
        """Pastes an object of another random image over one random labelled object of this one."""
        targets = np.flatnonzero(lab > 0)
        if len(targets) == 0:
            return img, b, lab
        for _ in range(8):  # a donor image with a labelled object
            d = int(self.rng.integers(len(self.images)))
            donors = np.flatnonzero(self.labels[d] > 0)
            if len(donors):
                k = int(self.rng.choice(donors))
                return paste_occluder(img, b, lab, self.images[d], self.boxes[d][k], int(self.labels[d][k]),
                                      int(self.rng.choice(targets)), self.rng)
        return img, b, lab

    def _finish(self, out, loc_t, conf_t, augment):
        x = torch.from_numpy(self.pre.normalise(out))
        if augment and self.jitter > 0:
            n = x.shape[0]
            g = torch.from_numpy(self.rng.uniform(1 - self.jitter, 1 + self.jitter, (n, 1, 1, 1)).astype(np.float32))
            c = torch.from_numpy(self.rng.uniform(1 - self.jitter, 1 + self.jitter, (n, 3, 1, 1)).astype(np.float32))
            o = torch.from_numpy(self.rng.uniform(-self.jitter, self.jitter, (n, 1, 1, 1)).astype(np.float32))
            x = (x * g * c + o).clamp(-1.0, 1.0)
        return x.contiguous(memory_format=torch.channels_last), loc_t, conf_t


# ------------------------------------------------------------------------------------ model folder

def load_checkpoint(path: str):
    if not os.path.isfile(path):
        raise ConfigError(f"{path}: no such checkpoint")
    ck = torch.load(path, map_location="cpu")
    cfg = ck["config"]
    model = build_model(cfg)
    model.load_state_dict(ck["model"])
    return model.eval(), cfg


def _yaml_list(v):
    return json.dumps(v)


def write_model_folder(model, cfg, out: str, tolerance=1e-4, check_images=None, log=print):
    import export
    os.makedirs(out, exist_ok=True)
    export.export_onnx(model, cfg["input_size"], os.path.join(out, "model.onnx"), tolerance,
                       check_inputs=check_images, log=log)
    with open(os.path.join(out, "labels.txt"), "w", encoding="utf-8") as f:
        f.write("".join(c + "\n" for c in cfg["classes"]))
    p = cfg["priors"]
    lines = [
        "# ssd_detector parameters for this model (written by tools/ssd/train.py; see docs/training.md).",
        "# Paths are relative to this file.",
        "model: model.onnx",
        "labels: labels.txt",
        f"input_size: {_yaml_list(cfg['input_size'])}      # [W, H] network input",
        f"roi: {_yaml_list(cfg['roi'])}   # [x, y, w, h] colour-image px cropped before the resize",
        f"swap_rb: {'true' if cfg['swap_rb'] else 'false'}",
        f"mean: {_yaml_list(cfg['mean'])}   # per channel, network channel order",
        f"scale: {cfg['scale']!r}",
        "priors:",
        f"  steps: {_yaml_list(p['steps'])}",
        f"  feature_maps: {_yaml_list(p['feature_maps'])}",
        f"  min_sizes: {_yaml_list(p['min_sizes'])}",
    ]
    if p.get("max_sizes"):
        lines.append(f"  max_sizes: {_yaml_list(p['max_sizes'])}")
    lines += [
        f"  aspect_ratios: {_yaml_list(p['aspect_ratios'])}",
        f"  clip: {'true' if p.get('clip') else 'false'}",
        f"  flip: {'true' if p.get('flip', True) else 'false'}",
        f"variances: {_yaml_list(cfg['variances'])}",
        f"score_threshold: {cfg['score_threshold']}",
        f"nms_threshold: {cfg['nms_threshold']}",
        f"top_k: {cfg['top_k']}",
        f"cross_class_nms_threshold: {cfg.get('cross_class_nms_threshold', 1.0)}",
    ]
    with open(os.path.join(out, "detector.yaml"), "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    log(f"model folder: {out} (model.onnx, labels.txt, detector.yaml)")


# ------------------------------------------------------------------------------------ main

def parse_args(argv):
    ap = argparse.ArgumentParser(description="Train the SSD detector on a Pascal VOC dataset.")
    ap.add_argument("--data", required=True, help="the VOC2007 folder (Annotations/, JPEGImages/, ImageSets/Main/)")
    ap.add_argument("--split", default="train", help="split list to train on (ImageSets/Main/<split>.txt)")
    ap.add_argument("--add-data", nargs=2, action="append", metavar=("FOLDER", "SPLIT"),
                    help="also train on this VOC folder's split (the same labels.txt; repeatable)")
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--epochs", type=float, default=12, help="passes over the split (fractions allowed)")
    ap.add_argument("--max-steps", type=int, default=0, help="stop after this many steps (0: no limit)")
    ap.add_argument("--batch", type=int, default=16)
    ap.add_argument("--lr", type=float, default=2e-3, help="peak learning rate (AdamW)")
    ap.add_argument("--weight-decay", type=float, default=1e-4)
    ap.add_argument("--warmup-steps", type=int, default=200)
    ap.add_argument("--schedule", choices=["cosine", "constant"], default="cosine",
                    help="after the linear warm-up: cosine decay to lr/100, or constant")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--cache-dir", default="", help="keep the resized images here as .npy (default: none)")
    ap.add_argument("--resume", action="store_true", help="continue from <out>/checkpoint.pt")
    ap.add_argument("--input-size", type=int, nargs=2, metavar=("W", "H"))
    ap.add_argument("--roi", type=int, nargs=4, metavar=("X", "Y", "W", "H"),
                    help="crop of the colour image; 0 0 0 0: the whole image")
    ap.add_argument("--config", help="JSON file overriding the model defaults (input_size, roi, priors, arch...)")
    ap.add_argument("--max-shift", type=int, default=0,
                    help="random translation, network px (0: none, and the matching is done once)")
    ap.add_argument("--time-budget-min", type=float, default=0,
                    help="also stop after this many minutes, the schedule following elapsed time (0: no limit)")
    ap.add_argument("--match-relative", type=float, default=0.0,
                    help="a box's match threshold is max(0.5, this x its best prior's IoU) (0: SSD's 0.5)")
    ap.add_argument("--occlude", type=float, default=0.0,
                    help="probability per image of pasting an object of another image in front of one of its "
                         "objects (0: never)")
    ap.add_argument("--init", help="start from this checkpoint's weights and model configuration (a fresh "
                                   "optimiser and schedule: fine-tuning)")
    ap.add_argument("--jitter", type=float, default=0.15, help="brightness/contrast jitter (0: none)")
    ap.add_argument("--arch", help=f"backbone (known: {', '.join(ssd.ARCHS)})")
    ap.add_argument("--limit", type=int, default=0, help="use only the first N images of the split")
    return ap.parse_args(argv)


def make_config(a, classes):
    cfg = json.loads(json.dumps(DEFAULTS))
    if a.config:
        try:
            with open(a.config, encoding="utf-8") as f:
                over = json.load(f)
        except (OSError, ValueError) as e:
            raise ConfigError(f"{a.config}: {e}") from None
        for k in over:
            if k not in cfg:
                raise ConfigError(f"{a.config}: unknown key '{k}' (known: {', '.join(cfg)})")
        cfg.update(over)
    if a.input_size:
        cfg["input_size"] = list(a.input_size)
    if a.roi:
        cfg["roi"] = None if a.roi == [0, 0, 0, 0] else list(a.roi)
    if a.arch:
        cfg["arch"] = a.arch
    cfg["classes"] = list(classes)
    return cfg


def main(argv=None):
    a = parse_args(argv)
    log = lambda s: print(s, flush=True)  # noqa: E731
    try:
        return train(a, log)
    except (ConfigError, voc.DatasetError) as e:
        print(f"train: error: {e}", file=sys.stderr)
        return 1


def train(a, log):
    import export
    torch.set_num_threads(a.threads)
    import cv2
    cv2.setNumThreads(a.threads)
    random.seed(a.seed)
    np.random.seed(a.seed)
    torch.manual_seed(a.seed)
    if a.batch < 1 or a.epochs <= 0:
        raise ConfigError("--batch must be >= 1 and --epochs > 0")
    if not 0.0 <= a.occlude <= 1.0:
        raise ConfigError(f"--occlude must be a probability, 0 ... 1 (got {a.occlude})")
    if not 0.0 <= a.match_relative <= 1.0:
        raise ConfigError(f"--match-relative must be in 0 ... 1 (0: SSD's fixed 0.5; got {a.match_relative})")

    if a.resume and a.init:
        raise ConfigError("--resume continues <out>/checkpoint.pt and --init starts afresh from another "
                          "checkpoint: give one of them")
    model_opts = [o for o, v in (("--input-size", a.input_size), ("--roi", a.roi), ("--config", a.config),
                                 ("--arch", a.arch)) if v]
    if model_opts and (a.resume or a.init):
        raise ConfigError(f"{', '.join(model_opts)}: with {'--resume' if a.resume else '--init'} the model is "
                          "the checkpoint's; leave out the model options")

    ds = voc.VocDataset(a.data, a.split)
    for folder, split in a.add_data or []:
        ds.extend(voc.VocDataset(folder, split))
    ck_path = os.path.join(a.out, "checkpoint.pt")
    ck = None
    if a.resume:
        if not os.path.isfile(ck_path):
            raise ConfigError(f"--resume: {ck_path} does not exist")
        ck = torch.load(ck_path, map_location="cpu")
        cfg = ck["config"]
    elif a.init:
        if not os.path.isfile(a.init):
            raise ConfigError(f"--init: {a.init} does not exist")
        init = torch.load(a.init, map_location="cpu")
        cfg = init["config"]
    else:
        cfg = make_config(a, ds.classes)
    if cfg["classes"] != ds.classes:
        raise ConfigError(f"the dataset's labels.txt lists {ds.classes}, the checkpoint {cfg['classes']}")
    if a.limit:
        ds.keep_first(a.limit)
    model = build_model(cfg)
    if a.init and not a.resume:
        model.load_state_dict(init["model"])
        log(f"train: starting from the weights of {a.init}")
    pre = preprocess_of(cfg)
    pc = prior_config(cfg)
    priors = torch.from_numpy(ssd.make_priors(pc, cfg["input_size"]))
    log(f"train: {len(ds)} images of '{ds.split}' in {', '.join([a.data] + [f for f, _ in a.add_data or []])}; {len(ds.classes)} classes; input "
        f"{cfg['input_size'][0]}x{cfg['input_size'][1]}, roi {cfg['roi']}; arch {cfg['arch']}, "
        f"{sum(p.numel() for p in model.parameters())} parameters, {len(priors)} priors")
    images = voc.load_images(ds, pre, a.cache_dir or None, log=log)
    data = TrainData(ds, images, pre, priors, cfg["variances"], a.max_shift, a.jitter, a.seed, a.occlude,
                     a.match_relative)
    coverage = data.prior_coverage()
    if coverage["boxes"]:
        log(f"train: priors: best IoU with each of the {coverage['boxes']} boxes (not difficult): median "
            f"{coverage['best_iou_median']}; {coverage['below_match']} below the 0.5 match threshold, "
            f"{coverage['below_match_plus_0.05']} below 0.55 (such boxes end with low scores: "
            f"fit min_sizes and aspect_ratios to them, docs/training.md)")

    model = model.to(memory_format=torch.channels_last)
    opt = torch.optim.AdamW(model.parameters(), lr=a.lr, weight_decay=a.weight_decay)
    steps_per_epoch = max(1, len(data) // a.batch)
    total = int(math.ceil(a.epochs * steps_per_epoch))
    if a.max_steps:
        total = min(total, a.max_steps)
    step = 0
    rng = np.random.default_rng(a.seed)
    if ck is not None:
        model.load_state_dict(ck["model"])
        opt.load_state_dict(ck["optimizer"])
        step = ck["step"]
        total = ck["total_steps"]
        rng = np.random.default_rng(a.seed + step)
        log(f"train: resumed at step {step}/{total}")

    budget_s = a.time_budget_min * 60.0
    t_start = time.time()

    def progress_fraction(s):
        f = (s - a.warmup_steps) / max(1, total - a.warmup_steps)
        if budget_s > 0:
            f = max(f, (time.time() - t_start) / budget_s)
        return f

    def lr_at(s):
        if s < a.warmup_steps:
            return a.lr * (s + 1) / a.warmup_steps
        if a.schedule == "constant":
            return a.lr
        t = progress_fraction(s)
        return a.lr * (0.01 + 0.99 * 0.5 * (1 + math.cos(math.pi * min(t, 1.0))))

    crit = ssd.MultiBoxLoss()
    prog = Progress(total)
    t0 = time.time()
    ema_l = ema_c = None
    order = rng.permutation(len(data))
    pos = (step % steps_per_epoch) * a.batch
    model.train()
    while step < total:
        if pos + a.batch > len(order):
            order = rng.permutation(len(data))
            pos = 0
        idx = np.sort(order[pos:pos + a.batch])
        pos += a.batch
        x, loc_t, conf_t = data.batch(idx)
        for g in opt.param_groups:
            g["lr"] = lr_at(step)
        loc_p, conf_p = model(x)
        ll, lc = crit(loc_p, conf_p, loc_t, conf_t)
        loss = ll + lc
        if not torch.isfinite(loss):
            raise ConfigError(f"the loss is {loss.item()} at step {step}: lower --lr")
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
        step += 1
        ema_l = ll.item() if ema_l is None else 0.95 * ema_l + 0.05 * ll.item()
        ema_c = lc.item() if ema_c is None else 0.95 * ema_c + 0.05 * lc.item()
        prog.update(step, f"loss {ema_l + ema_c:.3f} (loc {ema_l:.3f} conf {ema_c:.3f}) lr {lr_at(step - 1):.2e}")
        out_of_time = budget_s > 0 and time.time() - t_start >= budget_s
        if out_of_time:
            log(f"\ntrain: time budget of {a.time_budget_min:g} min reached at step {step}/{total}")
            total = step
        if step % steps_per_epoch == 0 or step == total:
            os.makedirs(a.out, exist_ok=True)
            torch.save({"config": cfg, "model": model.state_dict(), "optimizer": opt.state_dict(), "step": step,
                        "total_steps": total}, ck_path + ".tmp")
            os.replace(ck_path + ".tmp", ck_path)
    prog.close()
    train_s = time.time() - t0
    log(f"train: {step} steps in {fmt_time(train_s)}; final loss {ema_l + ema_c:.3f} (loc {ema_l:.3f}, "
        f"conf {ema_c:.3f})")
    model = model.to(memory_format=torch.contiguous_format).eval()
    check = [pre.normalise(images[i])[None] for i in range(min(2, len(images)))]
    try:
        write_model_folder(model, cfg, a.out, check_images=check, log=log)
    except export.ExportError as e:
        print(f"train: export failed: {e}", file=sys.stderr)
        return 2
    with open(os.path.join(a.out, "training.json"), "w", encoding="utf-8") as f:
        json.dump({"data": os.path.abspath(a.data), "split": a.split,
                   "add_data": [[os.path.abspath(f), sp] for f, sp in a.add_data or []], "images": len(ds), "steps": step,
                   "batch": a.batch, "epochs": step / steps_per_epoch, "lr": a.lr, "seed": a.seed,
                   "train_seconds": round(train_s, 1), "final_loss": ema_l + ema_c, "prior_coverage": coverage,
                   "match_relative": a.match_relative,
                   "command": " ".join(sys.argv)}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
