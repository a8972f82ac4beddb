#!/usr/bin/env python3
"""How well the reported uncertainty covers the truth, and what edge_error_px would make it cover it.

For each run folder of benchmarks/robustness.sh (result.yaml beside the sequence's gt.yaml), `c3reg evaluate`
gives the error of every parameter in the result's own parametrization; result.yaml gives the three parts of its
sigma (tiles, keyframes, resolution at the run's quality.edge_error_px c0). The resolution part scales with c,
so sigma_i(c)^2 = tiles_i^2 + keyframes_i^2 + (c / c0)^2 resolution_i^2. Prints, for each c, the share of runs
whose every parameter lies within 3 sigma, separately for a calibration group and a check group, so that c is
chosen on one set of runs and judged on another.

With --at C it also prints, per run, what the verdict's weakly_constrained test would see at edge_error_px = C
(the largest 3 sigma of rotation and of translation, and of the roll, whose sigma is scaled by C / c0 since the
resolution part is nearly all of it) beside whether the run succeeded (< 0.5 deg and < 0.5 mm mTRE).

Usage: uncertainty_calibration.py C3REG RUNS_DIR DATA_DIR [--calibrate PREFIX ...] [--check PREFIX ...] [--at C]
  run folders are RUNS_DIR/<mesh>-<trajectory>-seed<N>; their sequences DATA_DIR/<mesh>-<trajectory>-*-seed<N>.
  RUNS_DIR and DATA_DIR may each be several folders joined by ':'.
"""
import glob
import math
import os
import re
import subprocess
import sys

import yaml

NAMES = ["alpha_deg", "beta_deg", "gamma_deg", "tx_mm", "ty_mm", "tz_mm"]


def load(c3reg, run, data_dir):
    name = os.path.basename(run)
    mesh, traj, seed = re.match(r"(.+)-(simple|moderate|complex)-seed(\d+)$", name).groups()
    seqs = [p for d in data_dir.split(":") for p in glob.glob(os.path.join(d, f"{mesh}-{traj}-*-seed{seed}"))]
    if not seqs or not os.path.exists(os.path.join(run, "result.yaml")):
        return None
    out = subprocess.run([c3reg, "evaluate", os.path.join(run, "result.yaml"), "--gt", os.path.join(seqs[0], "gt.yaml")],
                         capture_output=True, text=True, check=True).stdout
    fields = dict(re.findall(r"^(\w+): (\S+)$", out, re.M))
    with open(os.path.join(run, "result.yaml")) as f:
        result = yaml.safe_load(f)
    u = result.get("uncertainty")
    if not u or not u.get("positive_definite"):
        return {"name": name, "errors": None}
    # The c the run used: result.yaml records it beside sigma; older results only have the config's value.
    c0 = result["uncertainty"].get("edge_error_px", result["config"]["quality"]["edge_error_px"])
    return {
        "name": name,
        "errors": [abs(float(fields["error_" + n])) for n in NAMES],
        "tiles": [float(u["sigma_tiles"][n]) for n in NAMES],
        "keyframes": [float(u["sigma_keyframes"][n]) for n in NAMES],
        "resolution": [float(u["sigma_resolution"][n]) / c0 for n in NAMES],  # per px
        "mtre": float(fields["mtre_mean_mm"]),
        "rotation_deg": float(fields["rotation_error_deg"]),
        "roll_per_px": float(u["roll_sigma_deg"]) / c0,
    }


def covered(run, c):
    if run["errors"] is None:
        return False
    for e, t, k, r in zip(run["errors"], run["tiles"], run["keyframes"], run["resolution"]):
        k = 0 if math.isinf(k) else k
        if e > 3 * math.sqrt(t * t + k * k + (c * r) ** 2):
            return False
    return True


def sigma(run, i, c):
    k = run["keyframes"][i]
    k = 0 if math.isinf(k) else k
    return math.sqrt(run["tiles"][i] ** 2 + k * k + (c * run["resolution"][i]) ** 2)


def main():
    c3reg, runs_dir, data_dir = sys.argv[1:4]
    groups = {"calibrate": [], "check": []}
    current = None
    at = None
    args = sys.argv[4:]
    if "--at" in args:
        i = args.index("--at")
        at = float(args[i + 1])
        del args[i:i + 2]
    for a in args:
        if a in ("--calibrate", "--check"):
            current = a[2:]
        elif current:
            groups[current].append(a)
    folders = sorted(d for r in runs_dir.split(":") for d in glob.glob(os.path.join(r, "*-seed*")) if os.path.isdir(d))
    runs = [r for r in (load(c3reg, d, data_dir) for d in folders) if r]
    def member(run, prefixes):
        return not prefixes or any(run["name"].startswith(p) for p in prefixes)
    cal = [r for r in runs if member(r, groups["calibrate"])]
    chk = [r for r in runs if groups["check"] and member(r, groups["check"])]
    print(f"{len(runs)} runs; calibration group {len(cal)}, check group {len(chk)}")
    print(f"{'edge_error_px':>14} {'calibrate: within 3 sigma':>26} {'check: within 3 sigma':>22}")
    for c in [0, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5, 0.75, 1, 1.5, 2, 3, 4]:
        a = sum(covered(r, c) for r in cal)
        b = sum(covered(r, c) for r in chk)
        print(f"{c:>14} {a:>10}/{len(cal)} ({100 * a / max(1, len(cal)):3.0f}%) {b:>10}/{len(chk)} ({100 * b / max(1, len(chk)):3.0f}%)")
    # The c at which sigma is a standard deviation: the RMS of error / sigma over every parameter of the calibration
    # runs is 1 (bisection; error / sigma falls as c grows).
    zs = lambda c: [r["errors"][i] / sigma(r, i, c) for r in cal if r["errors"] is not None for i in range(6)]
    if zs(1):
        lo, hi = 1e-3, 100.0
        for _ in range(60):
            mid = math.sqrt(lo * hi)
            lo, hi = (mid, hi) if math.sqrt(sum(z * z for z in zs(mid)) / len(zs(mid))) > 1 else (lo, mid)
        print(f"RMS of error / sigma over the calibration runs' {len(zs(1))} parameters is 1 at edge_error_px = {hi:.3f}")
    print("per run (c = 1): max |error| / sigma per parameter")
    for r in runs:
        if r["errors"] is None:
            print(f"  {r['name']}: no uncertainty (not at a minimum)")
            continue
        z = [e / math.sqrt(t * t + (0 if math.isinf(k) else k) ** 2 + r_ ** 2)
             for e, t, k, r_ in zip(r["errors"], r["tiles"], r["keyframes"], r["resolution"])]
        print(f"  {r['name']}: mTRE {r['mtre']:.3f} mm, max z {max(z):.2f} ({NAMES[z.index(max(z))]})")
    if at is None:
        return
    print(f"per run at edge_error_px = {at}: error, largest 3 sigma, and the weakly_constrained test (3 sigma > 0.5)")
    print(f"  {'run':<28} {'deg':>6} {'mTRE mm':>8} {'ok':>3} {'3s deg':>7} {'3s mm':>6} {'3s roll':>7} {'weak':>5} {'max z':>6}")
    for r in runs:
        if r["errors"] is None:
            continue
        rot3 = max(3 * sigma(r, i, at) for i in range(3))
        tra3 = max(3 * sigma(r, i, at) for i in range(3, 6))
        roll3 = 3 * r["roll_per_px"] * at
        ok = r["rotation_deg"] < 0.5 and r["mtre"] < 0.5
        weak = rot3 > 0.5 or tra3 > 0.5 or roll3 > 0.5
        z = max(r["errors"][i] / sigma(r, i, at) for i in range(6))
        print(f"  {r['name']:<28} {r['rotation_deg']:6.3f} {r['mtre']:8.3f} {'yes' if ok else 'NO':>3} {rot3:7.3f} {tra3:6.3f} "
              f"{roll3:7.3f} {'weak' if weak else '-':>5} {z:6.2f}")


if __name__ == "__main__":
    main()
