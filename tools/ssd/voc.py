"""Pascal VOC devkit reader and the detector's pre-processing.

The pre-processing is the model contract shared with the C++ ``ssd_detector`` node (docs/training.md):
crop to ``roi`` [x, y, w, h] (colour-image pixels) -> cv2.resize to ``input_size`` [W, H] with
INTER_AREA -> BGR->RGB when ``swap_rb`` -> float32 (pixel - mean[c]) * scale -> NCHW.
Boxes go the same way: x_net = (x_img - roi.x) * W / roi.w.
"""
from __future__ import annotations

import hashlib
import os
import sys
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import cv2
import numpy as np


class DatasetError(RuntimeError):
    """A dataset file is missing or malformed; the message names the file."""


@dataclass
class Sample:
    name: str
    width: int
    height: int
    boxes: np.ndarray      # [N, 4] float32 x1, y1, x2, y2 in colour-image pixels, 0-based, x2/y2 exclusive
    labels: np.ndarray     # [N] int64 class ids 1..C
    difficult: np.ndarray  # [N] bool


@dataclass
class Preprocess:
    input_size: tuple      # (W, H)
    roi: tuple | None      # (x, y, w, h) or None = whole image
    swap_rb: bool = True
    mean: tuple = (127.5, 127.5, 127.5)
    scale: float = 1.0 / 127.5

    def roi_for(self, width: int, height: int) -> tuple:
        if self.roi is None:
            return (0, 0, width, height)
        x, y, w, h = self.roi
        if x < 0 or y < 0 or w <= 0 or h <= 0 or x + w > width or y + h > height:
            raise DatasetError(f"roi [{x}, {y}, {w}, {h}] does not fit in the {width}x{height} image")
        return (x, y, w, h)

    def resize(self, bgr: np.ndarray) -> np.ndarray:
        """Crop + resize + channel order: uint8 HxWx3 in the network's channel order."""
        if bgr is None or bgr.ndim != 3 or bgr.shape[2] != 3:
            raise DatasetError("expected a 3-channel BGR image")
        x, y, w, h = self.roi_for(bgr.shape[1], bgr.shape[0])
        crop = bgr[y:y + h, x:x + w]
        out = cv2.resize(crop, tuple(self.input_size), interpolation=cv2.INTER_AREA)
        if self.swap_rb:
            out = cv2.cvtColor(out, cv2.COLOR_BGR2RGB)
        return out

    def normalise(self, img_u8: np.ndarray) -> np.ndarray:
        """uint8 [..., H, W, 3] -> float32 [..., 3, H, W]."""
        f = (img_u8.astype(np.float32) - np.asarray(self.mean, np.float32)) * np.float32(self.scale)
        return np.moveaxis(f, -1, -3).copy()

    def blob(self, bgr: np.ndarray) -> np.ndarray:
        return self.normalise(self.resize(bgr))[None]

    def boxes_to_net(self, boxes: np.ndarray, width: int, height: int) -> np.ndarray:
        x, y, w, h = self.roi_for(width, height)
        W, H = self.input_size
        b = boxes.astype(np.float32).copy()
        b[:, [0, 2]] = (b[:, [0, 2]] - x) * (W / w)
        b[:, [1, 3]] = (b[:, [1, 3]] - y) * (H / h)
        return b

    def boxes_to_image(self, boxes: np.ndarray, width: int, height: int) -> np.ndarray:
        x, y, w, h = self.roi_for(width, height)
        W, H = self.input_size
        b = boxes.astype(np.float32).copy()
        b[:, [0, 2]] = x + b[:, [0, 2]] * (w / W)
        b[:, [1, 3]] = y + b[:, [1, 3]] * (h / H)
        return b


def read_labels(path: str) -> list[str]:
    if not os.path.isfile(path):
        raise DatasetError(f"{path}: no such labels file")
    with open(path, encoding="utf-8") as f:
        names = [ln.strip() for ln in f if ln.strip()]
    if not names:
        raise DatasetError(f"{path}: the labels file is empty")
    if len(set(names)) != len(names):
        raise DatasetError(f"{path}: a class is listed twice")
    return names


class VocDataset:
    """A VOC2007-style folder: Annotations/, JPEGImages/, ImageSets/Main/<split>.txt, labels.txt."""

    def __init__(self, root: str, split: str, classes: list[str] | None = None):
        self.root = root
        self.split = split
        if not os.path.isdir(root):
            raise DatasetError(f"{root}: no such dataset folder")
        list_path = os.path.join(root, "ImageSets", "Main", f"{split}.txt")
        if not os.path.isfile(list_path):
            raise DatasetError(f"{list_path}: no such split list (split '{split}')")
        with open(list_path, encoding="utf-8") as f:
            self.names = [ln.strip() for ln in f if ln.strip()]
        if not self.names:
            raise DatasetError(f"{list_path}: the split list is empty")
        self.classes = classes if classes is not None else read_labels(os.path.join(root, "labels.txt"))
        self.class_ids = {c: i + 1 for i, c in enumerate(self.classes)}
        self.samples = [self._read_annotation(n) for n in self.names]
        self.image_paths = [os.path.join(root, "JPEGImages", f"{n}.jpg") for n in self.names]

    def extend(self, other: "VocDataset") -> None:
        """Appends another dataset's split (its images keep their own folder). Both must list the same
        classes in the same order, and no image name may be in both."""
        if other.classes != self.classes:
            raise DatasetError(f"{other.root}: labels.txt lists {other.classes}, {self.root} {self.classes}")
        clash = set(self.names) & set(other.names)
        if clash:
            raise DatasetError(f"{other.root}: image '{sorted(clash)[0]}' is also in {self.root} "
                               f"({len(clash)} names in both; give one of them another name_pattern)")
        self.names += other.names
        self.samples += other.samples
        self.image_paths += other.image_paths
        self.split = f"{self.split}+{other.split}"

    def keep_first(self, n: int) -> None:
        """Keeps the first n images only."""
        self.names = self.names[:n]
        self.samples = self.samples[:n]
        self.image_paths = self.image_paths[:n]

    def _read_annotation(self, name: str) -> Sample:
        path = os.path.join(self.root, "Annotations", f"{name}.xml")
        if not os.path.isfile(path):
            raise DatasetError(f"{path}: no such annotation file")
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError as e:
            raise DatasetError(f"{path}: not valid XML ({e})") from None
        try:
            size = root.find("size")
            width = int(size.find("width").text)
            height = int(size.find("height").text)
        except (AttributeError, TypeError, ValueError):
            raise DatasetError(f"{path}: missing or bad <size>") from None
        boxes, labels, difficult = [], [], []
        for k, obj in enumerate(root.findall("object")):
            cls = (obj.findtext("name") or "").strip()
            if cls not in self.class_ids:
                raise DatasetError(f"{path}: object {k} has class '{cls}', which labels.txt does not list")
            bb = obj.find("bndbox")
            try:
                b = [float(bb.find(t).text) for t in ("xmin", "ymin", "xmax", "ymax")]
            except (AttributeError, TypeError, ValueError):
                raise DatasetError(f"{path}: object {k} ({cls}) has a missing or bad <bndbox>") from None
            if not (b[2] >= b[0] and b[3] >= b[1]):
                raise DatasetError(f"{path}: object {k} ({cls}) has an empty box {b}")
            # VOC: 1-based inclusive pixels; here (as in the C++ BoxPx): x1 = xmin - 1, x2 = xmax.
            boxes.append([b[0] - 1.0, b[1] - 1.0, b[2], b[3]])
            labels.append(self.class_ids[cls])
            difficult.append((obj.findtext("difficult") or "0").strip() == "1")
        return Sample(name, width, height, np.asarray(boxes, np.float32).reshape(-1, 4),
                      np.asarray(labels, np.int64), np.asarray(difficult, bool))

    def image_path(self, i: int) -> str:
        return self.image_paths[i]

    def read_image(self, i: int) -> np.ndarray:
        path = self.image_path(i)
        img = cv2.imread(path, cv2.IMREAD_COLOR)
        if img is None:
            raise DatasetError(f"{path}: cannot read the image")
        s = self.samples[i]
        if img.shape[1] != s.width or img.shape[0] != s.height:
            raise DatasetError(f"{path}: the image is {img.shape[1]}x{img.shape[0]}, its annotation says "
                               f"{s.width}x{s.height}")
        return img

    def __len__(self) -> int:
        return len(self.names)


def cache_key(ds: VocDataset, pre: Preprocess) -> str:
    h = hashlib.sha1()
    h.update(os.path.abspath(ds.root).encode())
    h.update(ds.split.encode())
    h.update(repr((tuple(pre.input_size), pre.roi, pre.swap_rb)).encode())
    for p in ds.image_paths:
        st = os.stat(p)
        h.update(f"{os.path.abspath(p)}:{st.st_size}:{int(st.st_mtime)}".encode())
    return h.hexdigest()[:16]


def load_images(ds: VocDataset, pre: Preprocess, cache_dir: str | None, log=print) -> np.ndarray:
    """All images of the split pre-processed up to the resize: uint8 [N, H, W, 3].

    With cache_dir, the array is kept in <cache_dir>/<split>-<key>.npy so that later runs do not
    decode the JPEGs again; the key covers the dataset files, the roi, the input size and swap_rb.
    """
    W, H = pre.input_size
    path = None
    if cache_dir:
        os.makedirs(cache_dir, exist_ok=True)
        path = os.path.join(cache_dir, f"{ds.split}-{W}x{H}-{cache_key(ds, pre)}.npy")
        if os.path.isfile(path):
            arr = np.load(path, mmap_mode=None)
            if arr.shape == (len(ds), H, W, 3):
                log(f"images: {path} (cached)")
                return arr
    arr = np.empty((len(ds), H, W, 3), np.uint8)
    t0 = time.time()
    for i in range(len(ds)):
        arr[i] = pre.resize(ds.read_image(i))
        if (i + 1) % 200 == 0 or i + 1 == len(ds):
            log(f"images: decoded {i + 1}/{len(ds)} in {time.time() - t0:.0f} s")
    if path:
        tmp = path + ".tmp.npy"
        np.save(tmp, arr)
        os.replace(tmp, path)
    return arr
