#!/usr/bin/python3
"""Trains the paper's LeNet grasp classifier (step VI) on grasp images generated in simulation
(`vgrasp training-data`) and exports it to ONNX for core/classifier.h.

LeNet as in the paper and GPD (gpd-notes.md §(d)): conv 5x5 -> 20, max-pool 2, conv 5x5 -> 50,
max-pool 2, fully connected 500 with ReLU, fully connected 2. Inputs are the HDF5 uint8 images
scaled to [0, 1]. The held-out split is by scene seed, so no round contributes to both sides.
Run with Debian's /usr/bin/python3 (python3-torch, python3-onnx, python3-h5py).
"""
import argparse
import sys

import h5py
import numpy as np
import torch
import torch.nn as nn


class LeNet(nn.Module):
    def __init__(self, channels: int, pixels: int):
        super().__init__()
        self.features = nn.Sequential(
            nn.Conv2d(channels, 20, 5), nn.MaxPool2d(2),
            nn.Conv2d(20, 50, 5), nn.MaxPool2d(2))
        side = ((pixels - 4) // 2 - 4) // 2
        self.classifier = nn.Sequential(
            nn.Flatten(), nn.Linear(50 * side * side, 500), nn.ReLU(), nn.Linear(500, 2))

    def forward(self, x):
        return self.classifier(self.features(x))


def load(paths, label):
    images, labels, seeds = [], [], []
    for path in paths:
        try:
            with h5py.File(path, "r") as f:
                images.append(f["images"][:])
                labels.append(f["label_" + label][:])
                seeds.append(f["scene_seed"][:])
        except (OSError, KeyError) as e:
            sys.exit(f"train_classifier: {path}: not a vgrasp training file ({e})")
    x = np.concatenate(images)
    y = np.concatenate(labels).astype(np.int64)
    s = np.concatenate(seeds)
    keep = y >= 0  # -1: label not computed
    return x[keep], y[keep], s[keep]


def metrics(logits, y):
    pred = logits.argmax(1)
    tp = int(((pred == 1) & (y == 1)).sum()); tn = int(((pred == 0) & (y == 0)).sum())
    fp = int(((pred == 1) & (y == 0)).sum()); fn = int(((pred == 0) & (y == 1)).sum())
    n = max(1, len(y))
    recall = tp / max(1, tp + fn); specificity = tn / max(1, tn + fp)
    return {"n": len(y), "positives": int((y == 1).sum()), "accuracy": (tp + tn) / n,
            "precision": tp / max(1, tp + fp), "recall": recall,
            "balanced_accuracy": 0.5 * (recall + specificity)}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", nargs="+", required=True, help="HDF5 files from `vgrasp training-data`")
    ap.add_argument("--out", required=True, help="ONNX file to write")
    ap.add_argument("--label", choices=["physics", "geometric"], default="physics")
    ap.add_argument("--epochs", type=int, default=10)
    ap.add_argument("--max-steps", type=int, default=0, help="stop after this many steps (0: no limit)")
    ap.add_argument("--batch", type=int, default=64)
    ap.add_argument("--lr", type=float, default=1e-3)
    ap.add_argument("--holdout", type=float, default=0.2, help="share of scenes held out")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--check-out", help="also write a fixed batch and its scores (HDF5) for the C++ test")
    a = ap.parse_args()
    if not 0.0 < a.holdout < 1.0:
        sys.exit("train_classifier: --holdout must be in (0, 1)")

    torch.manual_seed(a.seed)
    torch.set_num_threads(2)
    x, y, s = load(a.data, a.label)
    if len(y) == 0:
        sys.exit("train_classifier: no labelled examples")
    scenes = np.unique(s)
    rng = np.random.default_rng(a.seed)
    held = set(rng.choice(scenes, size=max(1, int(round(a.holdout * len(scenes)))), replace=False).tolist())
    test = np.array([v in held for v in s])
    xt = torch.from_numpy(x[~test].astype(np.float32) / 255.0); yt = torch.from_numpy(y[~test])
    xv = torch.from_numpy(x[test].astype(np.float32) / 255.0); yv = torch.from_numpy(y[test])
    channels, pixels = x.shape[1], x.shape[2]
    net = LeNet(channels, pixels)
    # Class weights against imbalance: a net that calls everything negative must not look good.
    pos = max(1, int((yt == 1).sum())); neg = max(1, int((yt == 0).sum()))
    loss_fn = nn.CrossEntropyLoss(weight=torch.tensor([len(yt) / (2 * neg), len(yt) / (2 * pos)], dtype=torch.float32))
    opt = torch.optim.Adam(net.parameters(), lr=a.lr, weight_decay=5e-4)  # GPD's train_net3 settings
    steps = 0
    for epoch in range(a.epochs):
        perm = torch.randperm(len(yt))
        net.train()
        for i in range(0, len(yt), a.batch):
            idx = perm[i:i + a.batch]
            opt.zero_grad()
            loss = loss_fn(net(xt[idx]), yt[idx])
            loss.backward()
            opt.step()
            steps += 1
            if a.max_steps and steps >= a.max_steps:
                break
        net.eval()
        with torch.no_grad():
            m = metrics(net(xv), yv.numpy()) if len(yv) else {}
        print(f"epoch {epoch + 1}: loss {loss.item():.4f}  held-out {m}", flush=True)
        if a.max_steps and steps >= a.max_steps:
            break
    net.eval()
    dummy = torch.zeros(1, channels, pixels, pixels)
    torch.onnx.export(net, dummy, a.out, input_names=["x"], output_names=["logits"],
                      dynamic_axes={"x": {0: "n"}, "logits": {0: "n"}}, opset_version=11)
    with torch.no_grad():
        m_train = metrics(net(xt), yt.numpy())
        m_test = metrics(net(xv), yv.numpy()) if len(yv) else {}
    print(f"train: {m_train}")
    print(f"held-out scenes ({len(held)} of {len(scenes)}): {m_test}")
    if a.check_out:
        batch = torch.from_numpy(x[: min(16, len(x))].astype(np.float32) / 255.0)
        with torch.no_grad():
            logits = net(batch)
            scores = torch.tanh(0.5 * (logits[:, 1] - logits[:, 0]))
        with h5py.File(a.check_out, "w") as f:
            f["images"] = batch.numpy()
            f["scores"] = scores.numpy()
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
