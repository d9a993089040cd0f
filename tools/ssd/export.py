#!/usr/bin/python3
"""ONNX export of a trained SSD, checked against OpenCV's DNN module.

    /usr/bin/python3 tools/ssd/export.py --checkpoint out/checkpoint.pt --out out/

The exported graph takes `images` [1, 3, H, W] and gives `loc` [1, P, 4] and `conf` [1, P, C + 1]
(softmax inside). BatchNorm is folded into the convolutions, and the exporter's de-duplication of
equal initialisers (which writes Identity nodes on initialisers, which OpenCV 4.6 rejects) is turned
off. After writing the file, the model is loaded with cv2.dnn.readNetFromONNX and its outputs are
compared with torch's on fixed inputs; any difference above the tolerance is an error.
"""
from __future__ import annotations

import argparse
import contextlib
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ssd  # noqa: E402


class ExportError(RuntimeError):
    pass


OPSET = 11


@contextlib.contextmanager
def _no_initializer_dedup():
    """torch 1.13's exporter replaces equal initialisers by Identity nodes reading one of them;
    OpenCV 4.6 cannot import an Identity whose input is an initialiser. Keep every initialiser."""
    name = "_jit_pass_onnx_deduplicate_initializers"
    orig = getattr(torch._C, name, None)
    if orig is not None:
        setattr(torch._C, name, lambda graph, params, training: params)
    try:
        yield
    finally:
        if orig is not None:
            setattr(torch._C, name, orig)


def export_onnx(model: ssd.SSD, input_size, path: str, tolerance: float = 1e-4, check_inputs=None,
                log=print) -> float:
    """Writes `path` and checks it with OpenCV; returns the largest |torch - opencv| difference."""
    import cv2
    W, H = input_size
    m = ssd.fold_batchnorm(model.eval())
    m.softmax = True
    m = m.to(memory_format=torch.contiguous_format)
    dummy = torch.zeros(1, 3, H, W)
    tmp = path + ".tmp"
    with _no_initializer_dedup(), torch.no_grad():
        torch.onnx.export(m, dummy, tmp, input_names=["images"], output_names=["loc", "conf"],
                          opset_version=OPSET, do_constant_folding=True, export_params=True)
    try:
        net = cv2.dnn.readNetFromONNX(tmp)
    except cv2.error as e:
        os.remove(tmp)
        raise ExportError(f"OpenCV {cv2.__version__} cannot load the exported model: {e}") from None
    rng = np.random.default_rng(0)
    inputs = [rng.standard_normal((1, 3, H, W)).astype(np.float32)]
    inputs += [np.asarray(x, np.float32).reshape(1, 3, H, W) for x in (check_inputs or [])]
    ref = model.eval()
    worst = 0.0
    for x in inputs:
        with torch.no_grad():
            soft = ref.softmax
            ref.softmax = True
            tl, tc = ref(torch.from_numpy(x))
            ref.softmax = soft
        net.setInput(x)
        ol, oc = net.forward(["loc", "conf"])
        if ol.shape != tuple(tl.shape) or oc.shape != tuple(tc.shape):
            os.remove(tmp)
            raise ExportError(f"OpenCV's outputs have shapes {ol.shape}, {oc.shape}; torch's "
                              f"{tuple(tl.shape)}, {tuple(tc.shape)}")
        worst = max(worst, float(np.abs(ol - tl.numpy()).max()), float(np.abs(oc - tc.numpy()).max()))
    if not worst <= tolerance:
        os.remove(tmp)
        raise ExportError(f"OpenCV's outputs differ from torch's by {worst:.3g} (tolerance {tolerance:g})")
    os.replace(tmp, path)
    log(f"export: {path} ({os.path.getsize(path) / 1e6:.2f} MB, opset {OPSET}); OpenCV {cv2.__version__} "
        f"loads it, largest difference to torch {worst:.2g} over {len(inputs)} inputs")
    return worst


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--checkpoint", required=True, help="checkpoint.pt written by train.py")
    ap.add_argument("--out", required=True, help="folder for model.onnx, labels.txt, detector.yaml")
    ap.add_argument("--tolerance", type=float, default=1e-4)
    a = ap.parse_args(argv)
    import train
    try:
        model, cfg = train.load_checkpoint(a.checkpoint)
        train.write_model_folder(model, cfg, a.out, tolerance=a.tolerance)
    except (ExportError, train.ConfigError, OSError) as e:
        print(f"export: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
