#!/usr/bin/env python3
"""Scores a depth network as c3reg runs it: the ONNX file through OpenCV DNN (what the onnx plugin uses), on the
held-out splits of make_dataset.py, against the true depth.

    evaluate.py MODEL.onnx DATA_DIR [--splits heldout_texture unseen_mesh] [--out metrics.yaml]

Per frame, the prediction is first scaled by median(true) / median(predicted) over the valid pixels (the per-frame
scale that edges of log depth ignore, as in the usual monocular protocol), then AbsRel = mean |d - d*| / d*,
RMSE (mm) and δ < 1.25 (the fraction with max(d / d*, d* / d) < 1.25). The metrics are means over frames, with the
median and worst frame's AbsRel, and the inference time per frame (one thread count, stated).
"""
import argparse
import os
import platform
import sys
import time

import cv2
import numpy as np
import yaml

MAX_DEPTH_MM = 100.0


def frame_metrics(pred_mm, true_mm, valid):
    p, t = pred_mm[valid], true_mm[valid]
    p = p * (np.median(t) / max(np.median(p), 1e-6))
    ratio = np.maximum(p / t, t / np.maximum(p, 1e-6))
    return {"abs_rel": float(np.mean(np.abs(p - t) / t)), "rmse_mm": float(np.sqrt(np.mean((p - t) ** 2))),
            "delta_1.25": float(np.mean(ratio < 1.25))}


def run_split(net, path):
    z = np.load(path)
    rgb, depth, valid = z["rgb"], z["depth_mm"], z["valid"] > 0
    rows, times = [], []
    for i in range(len(rgb)):
        blob = cv2.dnn.blobFromImage(rgb[i].astype(np.float32) / 255.0)  # already RGB, as the plugin feeds it
        start = time.perf_counter()
        net.setInput(blob)
        out = net.forward()
        times.append(time.perf_counter() - start)
        rows.append(frame_metrics(out[0, 0] * MAX_DEPTH_MM, depth[i], valid[i]))
    abs_rel = np.array([r["abs_rel"] for r in rows])
    return {
        "frames": len(rows),
        "sequences": sorted(set(str(s) for s in z["sequence"])),
        "abs_rel": round(float(abs_rel.mean()), 4),
        "abs_rel_median": round(float(np.median(abs_rel)), 4),
        "abs_rel_worst": round(float(abs_rel.max()), 4),
        "rmse_mm": round(float(np.mean([r["rmse_mm"] for r in rows])), 3),
        "delta_1.25": round(float(np.mean([r["delta_1.25"] for r in rows])), 4),
        "ms_per_frame_median": round(1000 * float(np.median(times[1:] if len(times) > 1 else times)), 1),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("model")
    ap.add_argument("data")
    ap.add_argument("--splits", nargs="+", default=["heldout_texture", "unseen_mesh"])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out")
    a = ap.parse_args()
    cv2.setNumThreads(a.threads)
    try:
        net = cv2.dnn.readNetFromONNX(a.model)
    except cv2.error as e:
        sys.exit(f"evaluate: {a.model}: not an ONNX model OpenCV can read: {e}")
    result = {"model": os.path.abspath(a.model), "opencv": cv2.__version__, "threads": a.threads,
              "machine": f"{os.cpu_count()} cores, {platform.platform()}", "splits": {}}
    for split in a.splits:
        path = os.path.join(a.data, f"{split}.npz")
        if not os.path.isfile(path):
            sys.exit(f"evaluate: {path}: no such file (make_dataset.py writes it)")
        result["splits"][split] = run_split(net, path)
        print(split, result["splits"][split], flush=True)
    if a.out:
        with open(a.out, "w") as f:
            yaml.safe_dump(result, f, sort_keys=False)


if __name__ == "__main__":
    main()
