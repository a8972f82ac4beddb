#!/usr/bin/env python3
"""Makes the depth network's training and test pairs with c3reg itself: procedural phantoms and the CT colons,
`c3reg synth sequence --true-depth` for each sequence of recipe.py, then every frame and its true depth resized to
the network's input as the onnx plugin resizes (INTER_AREA), packed into one .npz per split.

    make_dataset.py C3REG OUT_DIR [--ct-dir data/gca-colon] [--jobs 2] [--only NAME ...]

Frames with nothing hit (looking past a mesh's open end) keep depth 0 there; the training ignores those pixels and
those outside the scope mask. Existing sequence folders are reused, so an interrupted run resumes.
"""
import argparse
import concurrent.futures
import os
import subprocess
import sys

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import recipe  # noqa: E402
from c3reg_io import FormatError, read_depth  # noqa: E402  (C3VD's 16-bit depth, as the C++ side writes it)

INPUT_W, INPUT_H = 320, 256  # the onnx plugin's default input size


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != 0:
        sys.exit(f"make_dataset: {' '.join(cmd)} failed ({p.returncode}):\n{p.stdout}")


def phantom_path(out, seed):
    return os.path.join(out, "meshes", f"phantom{seed}.obj")


def make_sequence(c3reg, out, seq):
    folder = os.path.join(out, "sequences", seq["name"])
    if os.path.isfile(os.path.join(folder, "gt.yaml")):
        return folder
    mesh = seq.get("mesh") or phantom_path(out, seq["phantom"])  # phantoms are made first, in main()
    cmd = [c3reg, "synth", "sequence", "--mesh", mesh, "--trajectory", seq["trajectory"], "--frames",
           str(seq["frames"]), "--scale", str(recipe.SCALE), "--fps", str(recipe.FPS), "--speed",
           str(recipe.SPEED_MM_S), "--texture", seq["texture"], "--specular", str(seq["specular"]), "--seed",
           str(seq["seed"]), "--true-depth", "--out", folder, "--overwrite"]
    if seq.get("centerline"):
        cmd += ["--centerline", seq["centerline"]]
    run(cmd)
    return folder


def load_pairs(folder, frames):
    """(rgb uint8 N x H x W x 3 in RGB order, depth float32 N x H x W in mm, valid uint8 N x H x W) at the input size."""
    mask = cv2.imread(os.path.join(folder, "mask.png"), cv2.IMREAD_GRAYSCALE)
    rgbs, depths, valids = [], [], []
    for f in range(frames):
        bgr = cv2.imread(os.path.join(folder, "rgb", f"{f:04d}.png"), cv2.IMREAD_COLOR)
        if bgr is None:
            sys.exit(f"make_dataset: {folder}: frame {f} is missing")
        try:
            depth = read_depth(os.path.join(folder, "depth_true", f"{f:04d}.png"), invalid=0)  # mm, 0 = no surface
        except FormatError as e:
            sys.exit(f"make_dataset: {e}")
        valid = ((depth > 0) & (mask > 0)).astype(np.float32)
        # Resize depth weighted by validity, so a pixel at a silhouette or the mask's rim is not pulled to 0.
        small_valid = cv2.resize(valid, (INPUT_W, INPUT_H), interpolation=cv2.INTER_AREA)
        small_depth = cv2.resize(depth * valid, (INPUT_W, INPUT_H), interpolation=cv2.INTER_AREA)
        ok = small_valid > 0.99
        small_depth = np.where(ok, small_depth / np.maximum(small_valid, 1e-6), 0).astype(np.float32)
        rgbs.append(cv2.cvtColor(cv2.resize(bgr, (INPUT_W, INPUT_H), interpolation=cv2.INTER_AREA), cv2.COLOR_BGR2RGB))
        depths.append(small_depth)
        valids.append(ok.astype(np.uint8))
    return np.stack(rgbs), np.stack(depths), np.stack(valids)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("c3reg")
    ap.add_argument("out")
    ap.add_argument("--ct-dir", default=os.path.join(os.path.dirname(__file__), "..", "..", "data", "gca-colon"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", nargs="*", help="names of recipe sequences (default: all); for the tests")
    ap.add_argument("--frames", type=int, help="frames per sequence instead of the recipe's (for the tests)")
    a = ap.parse_args()
    seqs = recipe.sequences(os.path.abspath(a.ct_dir))
    if a.only:
        unknown = set(a.only) - {s["name"] for s in seqs}
        if unknown:
            sys.exit(f"make_dataset: --only: not in the recipe: {', '.join(sorted(unknown))}")
        seqs = [s for s in seqs if s["name"] in a.only]
    if a.frames:
        for s in seqs:
            s["frames"] = a.frames
    os.makedirs(a.out, exist_ok=True)
    # Phantoms first, one at a time: two sequences of one seed must not both write its mesh.
    for s in seqs:
        if "phantom" in s:
            mesh = phantom_path(a.out, s["phantom"])
            if not os.path.isfile(mesh):
                os.makedirs(os.path.dirname(mesh), exist_ok=True)
                run([a.c3reg, "synth", "phantom", "--seed", str(s["phantom"]), "--length",
                     str(recipe.PHANTOM_LENGTH_MM), "--out", mesh, "--overwrite"])
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        folders = list(pool.map(lambda s: make_sequence(a.c3reg, a.out, s), seqs))
    splits = {}
    for s, folder in zip(seqs, folders):
        rgb, depth, valid = load_pairs(folder, s["frames"])
        entry = splits.setdefault(s["split"], {"rgb": [], "depth_mm": [], "valid": [], "sequence": []})
        entry["rgb"].append(rgb)
        entry["depth_mm"].append(depth)
        entry["valid"].append(valid)
        entry["sequence"] += [s["name"]] * len(rgb)
        print(f"{s['name']}: {len(rgb)} frames ({s['split']})", flush=True)
    for split, e in splits.items():
        path = os.path.join(a.out, f"{split}.npz")
        tmp = path + ".partial.npz"
        np.savez_compressed(tmp, rgb=np.concatenate(e["rgb"]), depth_mm=np.concatenate(e["depth_mm"]),
                            valid=np.concatenate(e["valid"]), sequence=np.array(e["sequence"]))
        os.replace(tmp, path)
        print(f"wrote {path}: {sum(len(r) for r in e['rgb'])} pairs", flush=True)


if __name__ == "__main__":
    main()
