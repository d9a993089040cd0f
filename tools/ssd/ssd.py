"""SSD with a small depthwise-separable backbone, its priors and its loss.

Priors follow the model contract (docs/training.md): for each head k, each cell row y, each cell
column x, each min size s: the s x s square, then (with max sizes) the sqrt(s * max) square, then for
each aspect ratio ar (width / height) the prior (s*sqrt(ar) x s/sqrt(ar)) and, with flip (the default, as
Caffe's PriorBox), its transpose (s/sqrt(ar) x s*sqrt(ar)). Centres
((x + 0.5) * step / W, (y + 0.5) * step / H); sizes normalised by W and H.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F


@dataclass
class PriorConfig:
    steps: list
    feature_maps: list            # [[w, h], ...]
    min_sizes: list               # [[s, ...], ...]
    max_sizes: list | None        # [[m, ...], ...] or None
    aspect_ratios: list           # [[ar, ...], ...], width / height
    clip: bool = False
    flip: bool = True             # each aspect ratio also gives its transpose (1 / ar)

    def priors_per_cell(self, k: int) -> int:
        n = len(self.min_sizes[k])
        return n * (1 + (1 if self.max_sizes else 0) + (2 if self.flip else 1) * len(self.aspect_ratios[k]))

    def validate(self, input_size):
        W, H = input_size
        K = len(self.steps)
        for name in ("feature_maps", "min_sizes", "aspect_ratios"):
            if len(getattr(self, name)) != K:
                raise ValueError(f"priors: {name} has {len(getattr(self, name))} entries, steps has {K}")
        if self.max_sizes is not None:
            if len(self.max_sizes) != K:
                raise ValueError(f"priors: max_sizes has {len(self.max_sizes)} entries, steps has {K}")
            for k in range(K):
                if len(self.max_sizes[k]) != len(self.min_sizes[k]):
                    raise ValueError(f"priors: head {k}: max_sizes and min_sizes differ in length")
        for k in range(K):
            if any(not ar > 0 for ar in self.aspect_ratios[k]):
                raise ValueError(f"priors: head {k}: aspect ratios must be > 0")
            fw, fh = self.feature_maps[k]
            if fw != math.ceil(W / self.steps[k]) or fh != math.ceil(H / self.steps[k]):
                raise ValueError(f"priors: head {k}: feature map {fw}x{fh} does not match input {W}x{H} "
                                 f"at step {self.steps[k]}")

    def to_dict(self):
        d = {"steps": list(self.steps), "feature_maps": [list(f) for f in self.feature_maps],
             "min_sizes": [list(m) for m in self.min_sizes]}
        if self.max_sizes is not None:
            d["max_sizes"] = [list(m) for m in self.max_sizes]
        d["aspect_ratios"] = [list(a) for a in self.aspect_ratios]
        d["clip"] = bool(self.clip)
        d["flip"] = bool(self.flip)
        return d


def make_priors(cfg: PriorConfig, input_size) -> np.ndarray:
    """[P, 4] float32 (cx, cy, w, h), normalised to the network input."""
    W, H = input_size
    out = []
    for k, step in enumerate(cfg.steps):
        fw, fh = cfg.feature_maps[k]
        for y in range(fh):
            for x in range(fw):
                cx = (x + 0.5) * step / W
                cy = (y + 0.5) * step / H
                for i, s in enumerate(cfg.min_sizes[k]):
                    out.append((cx, cy, s / W, s / H))
                    if cfg.max_sizes:
                        sp = math.sqrt(s * cfg.max_sizes[k][i])
                        out.append((cx, cy, sp / W, sp / H))
                    for ar in cfg.aspect_ratios[k]:
                        r = math.sqrt(ar)
                        out.append((cx, cy, s * r / W, s / r / H))
                        if cfg.flip:
                            out.append((cx, cy, s / r / W, s * r / H))
    p = np.asarray(out, np.float32)
    if cfg.clip:
        p = np.clip(p, 0.0, 1.0)
    return p


# ----------------------------------------------------------------------------------------- model

def conv_bn(cin, cout, stride):
    return nn.Sequential(nn.Conv2d(cin, cout, 3, stride, 1, bias=False), nn.BatchNorm2d(cout), nn.ReLU(inplace=True))


def dw_sep(cin, cout, stride):
    """Depthwise 3x3 + pointwise 1x1, each with BatchNorm and ReLU (MobileNet v1 block)."""
    return nn.Sequential(
        nn.Conv2d(cin, cin, 3, stride, 1, groups=cin, bias=False), nn.BatchNorm2d(cin), nn.ReLU(inplace=True),
        nn.Conv2d(cin, cout, 1, 1, 0, bias=False), nn.BatchNorm2d(cout), nn.ReLU(inplace=True))


class Head(nn.Module):
    """A 3x3 convolution to the outputs (loc or conf of n priors per cell)."""

    def __init__(self, cin, cout):
        super().__init__()
        self.pw = nn.Conv2d(cin, cout, 3, 1, 1)

    def forward(self, x):
        return self.pw(x)


# Backbone stages: (out channels, stride) of each block; a head taps the end of each stage listed in TAPS.
ARCHS = {
    # stride:       2        4                 8                  16                   32           64
    "dense": [[("c", 16, 2)], [("c", 32, 2)], [("c", 64, 2), ("c", 64, 1)],
              [("c", 96, 2), ("c", 96, 1)], [("c", 128, 2), ("c", 128, 1)]],
    "dense_s": [[("c", 16, 2)], [("c", 24, 2), ("c", 24, 1)], [("c", 48, 2), ("c", 48, 1)],
              [("c", 80, 2), ("c", 80, 1)], [("c", 112, 2), ("c", 112, 1)], [("c", 128, 2)]],
    # A 4x4 stride-4 stem straight to a quarter of the input (no full- or half-resolution activations to
    # keep, which dominate the cost of training on a CPU), then 3x3 convolutions.
    "lite": [[("p", 32, 4)], [("c", 48, 2), ("c", 48, 1)], [("c", 80, 2), ("c", 80, 1)],
             [("c", 112, 2), ("c", 112, 1)]],
    # "lite" one 3x3 convolution deeper in each stage and wider at strides 16 and 32: more context
    # (the stride-8 head sees 60 input px instead of 44) for objects partly hidden in clutter.
    "lite3": [[("p", 32, 4)], [("c", 48, 2), ("c", 48, 1), ("c", 48, 1)],
              [("c", 96, 2), ("c", 96, 1), ("c", 96, 1)], [("c", 128, 2), ("c", 128, 1), ("c", 128, 1)]],
    "tiny": [[("c", 16, 2), ("d", 32, 1)], [("d", 48, 2), ("d", 48, 1)], [("d", 96, 2), ("d", 96, 1)],
             [("d", 160, 2), ("d", 160, 1)], [("d", 192, 2), ("d", 192, 1)], [("d", 192, 2)]],
}


class SSD(nn.Module):
    """Backbone of stages; heads on stages 2.. (strides 8, 16, 32, 64)."""

    def __init__(self, num_classes: int, priors_per_cell: list, arch: str = "tiny", softmax: bool = False):
        super().__init__()
        self.num_classes = num_classes
        self.softmax = softmax
        stages = []
        cin = 3
        chans = []
        for stage in ARCHS[arch]:
            layers = []
            for kind, cout, stride in stage:
                if kind == "c":
                    layers.append(conv_bn(cin, cout, stride))
                elif kind == "p":
                    layers.append(nn.Sequential(nn.Conv2d(cin, cout, stride, stride, 0, bias=False),
                                                nn.BatchNorm2d(cout), nn.ReLU(inplace=True)))
                else:
                    layers.append(dw_sep(cin, cout, stride))
                cin = cout
            stages.append(nn.Sequential(*layers))
            chans.append(cin)
        self.stages = nn.ModuleList(stages)
        self.first_tap = len(stages) - len(priors_per_cell)
        tap_ch = chans[self.first_tap:]
        self.loc = nn.ModuleList([Head(c, n * 4) for c, n in zip(tap_ch, priors_per_cell)])
        self.conf = nn.ModuleList([Head(c, n * (num_classes + 1)) for c, n in zip(tap_ch, priors_per_cell)])
        for m in self.modules():
            if isinstance(m, nn.Conv2d):
                nn.init.kaiming_normal_(m.weight, mode="fan_out", nonlinearity="relu")
                if m.bias is not None:
                    nn.init.zeros_(m.bias)
        # Start with background likely (focal-loss style prior) so early training is stable.
        for h in self.conf:
            nn.init.normal_(h.pw.weight, std=0.01)
            b = h.pw.bias.data.view(-1, num_classes + 1)
            b.zero_()
            b[:, 0] = math.log(0.99 * num_classes / 0.01)
        for h in self.loc:
            nn.init.normal_(h.pw.weight, std=0.01)

    def forward(self, x):
        feats = []
        for i, s in enumerate(self.stages):
            x = s(x)
            if i >= self.first_tap:
                feats.append(x)
        B = x.shape[0]
        locs, confs = [], []
        for f, lh, ch in zip(feats, self.loc, self.conf):
            locs.append(lh(f).permute(0, 2, 3, 1).reshape(B, -1, 4))
            confs.append(ch(f).permute(0, 2, 3, 1).reshape(B, -1, self.num_classes + 1))
        loc = torch.cat(locs, 1)
        conf = torch.cat(confs, 1)
        if self.softmax:
            conf = torch.softmax(conf, dim=-1)
        return loc, conf


# ------------------------------------------------------------------------------------- box coding

def box_iou(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """IoU of corner boxes a [N,4] and b [M,4] -> [N, M]."""
    lt = torch.max(a[:, None, :2], b[None, :, :2])
    rb = torch.min(a[:, None, 2:], b[None, :, 2:])
    wh = (rb - lt).clamp(min=0)
    inter = wh[..., 0] * wh[..., 1]
    area_a = (a[:, 2] - a[:, 0]) * (a[:, 3] - a[:, 1])
    area_b = (b[:, 2] - b[:, 0]) * (b[:, 3] - b[:, 1])
    return inter / (area_a[:, None] + area_b[None, :] - inter)


def center_to_corners(p):
    return torch.cat([p[:, :2] - p[:, 2:] / 2, p[:, :2] + p[:, 2:] / 2], 1)


def encode(boxes, priors, variances):
    """Corner boxes [P,4] matched to priors (cx,cy,w,h) [P,4] -> offsets [P,4]."""
    cxcy = ((boxes[:, :2] + boxes[:, 2:]) / 2 - priors[:, :2]) / (variances[0] * priors[:, 2:])
    wh = torch.log(((boxes[:, 2:] - boxes[:, :2]) / priors[:, 2:]).clamp(min=1e-6)) / variances[1]
    return torch.cat([cxcy, wh], 1)


def decode(loc, priors, variances):
    cxcy = priors[:, :2] + loc[:, :2] * variances[0] * priors[:, 2:]
    wh = priors[:, 2:] * torch.exp(loc[:, 2:] * variances[1])
    return torch.cat([cxcy - wh / 2, cxcy + wh / 2], 1)


def match(gt_boxes, gt_labels, priors, variances, iou_threshold=0.5, relative=0.0):
    """SSD matching: each prior takes the ground-truth box it overlaps most when IoU >= threshold;
    each ground-truth box also takes its best prior. gt_boxes normalised corners [G,4], labels [G]
    (1..C; a label of -1 marks a difficult box: priors matched to it are ignored in the loss).
    With `relative` > 0 a box's threshold is max(iou_threshold, relative x its best prior's IoU): a
    box that some prior fits closely is not also taught to the loosely fitting priors of another
    head, whose cells may not see all of it (an adaptive threshold, as ATSS's, in its simplest form).
    Returns loc targets [P,4] and conf targets [P] (0 background, -1 ignore)."""
    P = priors.shape[0]
    if gt_boxes.numel() == 0:
        return torch.zeros(P, 4), torch.zeros(P, dtype=torch.long)
    iou = box_iou(gt_boxes, center_to_corners(priors))        # [G, P]
    best_gt_iou, best_gt = iou.max(0)                          # per prior
    best_prior_iou, best_prior = iou.max(1)                    # per gt
    threshold = iou_threshold            # per prior, from the box it overlaps most, with `relative`
    if relative > 0:
        threshold = torch.clamp(relative * best_prior_iou, min=iou_threshold)[best_gt]
    best_gt_iou.index_fill_(0, best_prior, 2.0)
    for g in range(best_prior.shape[0]):
        best_gt[best_prior[g]] = g
    labels = gt_labels[best_gt].clone()
    labels[best_gt_iou < threshold] = 0       # a prior matched to a difficult box keeps -1: ignored
    loc_t = encode(gt_boxes[best_gt], priors, variances)
    return loc_t, labels


def prior_coverage(gt_boxes: torch.Tensor, priors: torch.Tensor, iou_threshold=0.5) -> dict:
    """How well the priors fit the boxes: each box's best prior IoU (normalised corners [G,4]).
    A box whose best prior is below the match threshold has a single positive prior (its best, forced
    by the matching); one just above it has few, and which ones flips with every pixel it moves. Both
    are taught inconsistently and end with low scores, so this is worth seeing before training."""
    if gt_boxes.numel() == 0:
        return {"boxes": 0}
    corners = center_to_corners(priors)
    # In chunks: box_iou holds [boxes, priors, 2] intermediates (a whole dataset at once: many GB).
    best = torch.cat([box_iou(g, corners).max(1).values for g in torch.split(gt_boxes, 256)])
    return {"boxes": int(best.numel()), "best_iou_median": round(float(best.median()), 3),
            "below_match": int((best < iou_threshold).sum()),
            "below_match_plus_0.05": int((best < iou_threshold + 0.05).sum())}


class MultiBoxLoss(nn.Module):
    """Smooth-L1 on the matched priors' offsets + cross-entropy with hard negative mining (3:1),
    both divided by the number of matched priors (SSD, Liu et al. 2016)."""

    def __init__(self, neg_pos_ratio=3):
        super().__init__()
        self.neg_pos_ratio = neg_pos_ratio

    def forward(self, loc_p, conf_p, loc_t, conf_t):
        pos = conf_t > 0
        ignore = conf_t < 0
        n_pos = pos.sum().clamp(min=1).float()
        loc_loss = F.smooth_l1_loss(loc_p[pos], loc_t[pos], reduction="sum")
        C = conf_p.shape[-1]
        target = conf_t.clamp(min=0)
        ce = F.cross_entropy(conf_p.reshape(-1, C), target.reshape(-1), reduction="none").view_as(conf_t)
        with torch.no_grad():
            mining = ce.clone()
            mining[pos | ignore] = 0
            _, idx = mining.sort(1, descending=True)
            _, rank = idx.sort(1)
            n_neg = (self.neg_pos_ratio * pos.sum(1, keepdim=True)).clamp(min=self.neg_pos_ratio, max=pos.shape[1] - 1)
            neg = rank < n_neg
            neg &= ~ignore
        conf_loss = ce[pos | neg].sum()
        return loc_loss / n_pos, conf_loss / n_pos


def fold_batchnorm(model: nn.Module) -> nn.Module:
    """A copy of the model with every Conv2d + BatchNorm2d pair replaced by one Conv2d with bias
    (the BN's running statistics folded in), for export. The model must be in eval mode."""
    import copy
    m = copy.deepcopy(model).eval()

    def fold(seq: nn.Sequential):
        mods = list(seq.children())
        out = []
        i = 0
        while i < len(mods):
            a = mods[i]
            if isinstance(a, nn.Conv2d) and i + 1 < len(mods) and isinstance(mods[i + 1], nn.BatchNorm2d):
                bn = mods[i + 1]
                conv = nn.Conv2d(a.in_channels, a.out_channels, a.kernel_size, a.stride, a.padding,
                                 a.dilation, a.groups, bias=True)
                std = torch.sqrt(bn.running_var + bn.eps)
                g = bn.weight / std
                conv.weight.data = a.weight.data * g.view(-1, 1, 1, 1)
                b0 = a.bias.data if a.bias is not None else torch.zeros_like(bn.running_mean)
                conv.bias.data = (b0 - bn.running_mean) * g + bn.bias
                out.append(conv)
                i += 2
            else:
                if isinstance(a, nn.ReLU):
                    a = nn.ReLU(inplace=False)
                out.append(a)
                i += 1
        return nn.Sequential(*out)

    def walk(mod: nn.Module):
        for name, child in list(mod.named_children()):
            if isinstance(child, nn.Sequential):
                walk(child)
                setattr(mod, name, fold(child))
            else:
                walk(child)
    walk(m)
    return m
