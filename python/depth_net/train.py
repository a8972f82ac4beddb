#!/usr/bin/env python3
"""Trains c3reg's depth network (model.py) on make_dataset.py's pairs, seeded, on the CPU, and exports it to ONNX.

    train.py DATA_DIR OUT_DIR [--steps 4000] [--seed 1] [--threads 2] [--batch 4] [--width 16]

Writes OUT_DIR/depth_pix2pix.onnx (input "rgb": 1 x 3 x 256 x 320, RGB / 255; output "depth": depth / 100 mm), the
PyTorch checkpoint, training.yaml (the command, seed, versions, machine, data, loss curve) and a log. The
generator's loss is pix2pix's, L1 plus an adversarial term, with the L1 taken on log depth and made invariant to a
per-frame scale: edges are taken on log depth, and one frame's brightness cannot tell a near dark wall from a far
bright one (the exposure augmentation below makes sure it does not try).
"""
import argparse
import os
import platform
import random
import sys
import time

import numpy as np
import torch
import torch.nn.functional as F
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from model import PatchDiscriminator, UNetGenerator  # noqa: E402

MAX_DEPTH_MM = 100.0  # C3VD's depth range; the output is depth / MAX_DEPTH_MM
MIN_DEPTH_MM = 0.5


def seed_everything(seed):
    random.seed(seed)
    np.random.seed(seed)
    torch.manual_seed(seed)


def augment(rgb, rng):
    """Colour and sensor variety beyond the three training textures: per-channel gain (hue), exposure, gamma,
    noise, and a mirror. rgb: float32 N x 3 x H x W in [0, 1]; returns the same shape and a flip flag per frame."""
    n = rgb.shape[0]
    gain = rng.uniform(0.8, 1.2, size=(n, 3, 1, 1)) * rng.uniform(0.6, 1.4, size=(n, 1, 1, 1))
    gamma = rng.uniform(0.8, 1.25, size=(n, 1, 1, 1))
    noise = rng.normal(0, 1, size=rgb.shape) * rng.uniform(0, 0.02, size=(n, 1, 1, 1))
    out = np.clip(np.clip(rgb * gain, 0, 1) ** gamma + noise, 0, 1).astype(np.float32)
    flip = rng.uniform(size=n) < 0.5
    return out, flip


def log_depth_l1(pred, target_mm, valid):
    """Mean |log p - log t - m| over valid pixels, m the per-frame median of log p - log t (scale-invariant), plus a
    tenth of the plain term so the output stays in metric range."""
    log_p = torch.log(torch.clamp(pred * MAX_DEPTH_MM, min=MIN_DEPTH_MM))
    log_t = torch.log(torch.clamp(target_mm, min=MIN_DEPTH_MM))
    diff = log_p - log_t
    total = pred.new_zeros(())
    for i in range(diff.shape[0]):
        d = diff[i][valid[i] > 0]
        if d.numel() == 0:
            continue
        total = total + (d - d.detach().median()).abs().mean() + 0.1 * d.abs().mean()
    return total / diff.shape[0]


def depth_code(depth_mm):
    """Depth as the discriminator sees it: log depth mapped to about [-1, 1] over 0.5-100 mm."""
    lo, hi = np.log(MIN_DEPTH_MM), np.log(MAX_DEPTH_MM)
    return 2 * (torch.log(torch.clamp(depth_mm, min=MIN_DEPTH_MM)) - lo) / (hi - lo) - 1


def load(path):
    z = np.load(path)
    return z["rgb"], z["depth_mm"], z["valid"]


def export_onnx(gen, path, h, w):
    gen.eval()
    tmp = path + ".partial"
    with torch.no_grad():
        torch.onnx.export(gen, torch.zeros(1, 3, h, w), tmp, input_names=["rgb"], output_names=["depth"],
                          opset_version=11, do_constant_folding=True)
    os.replace(tmp, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("data")
    ap.add_argument("out")
    ap.add_argument("--steps", type=int, default=4000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--batch", type=int, default=4)
    ap.add_argument("--width", type=int, default=16, help="generator channels at the first level")
    ap.add_argument("--lr", type=float, default=2e-4)
    ap.add_argument("--adv-weight", type=float, default=0.01,
                    help="adversarial term against the L1 (pix2pix: 1 against 100)")
    a = ap.parse_args()
    torch.set_num_threads(a.threads)
    seed_everything(a.seed)
    rng = np.random.default_rng(a.seed)
    rgb_u8, depth_mm, valid = load(os.path.join(a.data, "train.npz"))
    n, h, w = depth_mm.shape
    print(f"train: {n} pairs of {w}x{h}", flush=True)
    os.makedirs(a.out, exist_ok=True)

    gen, disc = UNetGenerator(a.width), PatchDiscriminator()
    opt_g = torch.optim.Adam(gen.parameters(), lr=a.lr, betas=(0.5, 0.999))
    opt_d = torch.optim.Adam(disc.parameters(), lr=a.lr, betas=(0.5, 0.999))
    curve = []
    t0 = time.time()
    for step in range(1, a.steps + 1):
        # pix2pix's schedule: the rate constant for the first half, then falling linearly to 0.
        for opt in (opt_g, opt_d):
            for group in opt.param_groups:
                group["lr"] = a.lr * min(1.0, 2.0 * (a.steps - step + 1) / a.steps)
        idx = rng.choice(n, size=a.batch, replace=False)
        x, flip = augment(rgb_u8[idx].transpose(0, 3, 1, 2).astype(np.float32) / 255.0, rng)
        t, v = depth_mm[idx][:, None], valid[idx][:, None].astype(np.float32)
        x[flip], t[flip], v[flip] = x[flip][..., ::-1], t[flip][..., ::-1], v[flip][..., ::-1]
        x, t, v = (torch.from_numpy(np.ascontiguousarray(a_)) for a_ in (x, t, v))
        # Where nothing was hit or outside the mask, the discriminator sees the far limit in both images.
        t_code = depth_code(torch.where(v > 0, t, torch.full_like(t, MAX_DEPTH_MM)))

        pred = gen(x)
        p_code = depth_code(torch.where(v > 0, pred * MAX_DEPTH_MM, torch.full_like(pred, MAX_DEPTH_MM)))
        opt_d.zero_grad()
        real, fake = disc(x, t_code), disc(x, p_code.detach())
        loss_d = 0.5 * (F.binary_cross_entropy_with_logits(real, torch.ones_like(real)) +
                        F.binary_cross_entropy_with_logits(fake, torch.zeros_like(fake)))
        loss_d.backward()
        opt_d.step()

        opt_g.zero_grad()
        fake = disc(x, p_code)
        loss_adv = F.binary_cross_entropy_with_logits(fake, torch.ones_like(fake))
        loss_l1 = log_depth_l1(pred, t, v)
        (loss_l1 + a.adv_weight * loss_adv).backward()
        opt_g.step()
        if step % 50 == 0 or step == a.steps:
            curve.append({"step": step, "l1_log": round(float(loss_l1), 5), "adv": round(float(loss_adv), 4),
                          "disc": round(float(loss_d), 4), "seconds": round(time.time() - t0, 1)})
            print(curve[-1], flush=True)
    seconds = time.time() - t0

    torch.save({"generator": gen.state_dict(), "width": a.width}, os.path.join(a.out, "depth_pix2pix.pt"))
    onnx_path = os.path.join(a.out, "depth_pix2pix.onnx")
    export_onnx(gen, onnx_path, h, w)
    record = {
        "command": " ".join(sys.argv),
        "seed": a.seed, "steps": a.steps, "batch": a.batch, "width": a.width, "lr": a.lr, "adv_weight": a.adv_weight,
        "threads": a.threads, "train_pairs": int(n), "input": {"width_px": int(w), "height_px": int(h),
                                                                  "normalize": "unit", "output": "depth",
                                                                  "output_scale_mm": MAX_DEPTH_MM},
        "parameters": int(sum(p.numel() for p in gen.parameters())),
        "seconds": round(seconds, 1),
        "torch": str(torch.__version__), "numpy": str(np.__version__), "python": platform.python_version(),
        "machine": f"{os.cpu_count()} cores, {platform.processor() or platform.machine()}, {platform.platform()}",
        "curve": curve,
    }
    with open(os.path.join(a.out, "training.yaml"), "w") as f:
        yaml.safe_dump(record, f, sort_keys=False)
    print(f"wrote {onnx_path} ({os.path.getsize(onnx_path) / 1e6:.1f} MB) after {seconds:.0f} s", flush=True)


if __name__ == "__main__":
    main()
