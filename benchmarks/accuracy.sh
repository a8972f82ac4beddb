#!/usr/bin/env bash
# Accuracy over several seeds (the issue's floor: <= 0.25 deg and <= 0.5 mm on moderate sequences, K = 5,
# 1350x1080, GAN-like depth): for each seed a phantom, a sequence with a hidden ground truth, a registration from
# the perturbed start, and the paper's equation-8 errors. Prints one row per seed and the mean, with the machine.
# Usage: benchmarks/accuracy.sh [BUILD_DIR] [SEEDS...]   (default seeds 1 2 3 4 5)
set -euo pipefail
BUILD=${1:-build}
shift || true
SEEDS=${*:-1 2 3 4 5}
WORK=${ACCURACY_WORK:-$BUILD/accuracy-data}
source "$(dirname "$0")/common.sh"
TRAJECTORY=${TRAJECTORY:-moderate}
FRAMES=${FRAMES:-100}
SCALE=${SCALE:-1}  # image scale of the synthetic camera (1 = 1350x1080)
bench_header
echo "trajectory $TRAJECTORY, $FRAMES frames at scale $SCALE, default registration config written by c3reg synth sequence"
printf "%-5s %10s %10s %10s %10s %8s %8s\n" seed rot0_deg trans0_mm rot_deg trans_mm evals wall_s
rows=()
for seed in $SEEDS; do
  d="$WORK/seed$seed"
  seq="$d/sequence-$TRAJECTORY-${FRAMES}f-x$SCALE"  # cached per setting: a sequence made for another is never reused
  [ -f "$d/phantom.obj" ] || { mkdir -p "$d"; "$C3REG" synth phantom --out "$d/phantom.obj" --seed "$seed" > /dev/null; }
  [ -f "$seq/gt.yaml" ] || "$C3REG" synth sequence --mesh "$d/phantom.obj" --trajectory "$TRAJECTORY" \
      --frames "$FRAMES" --scale "$SCALE" --seed "$seed" --out "$seq" > /dev/null
  "$C3REG" register "$seq/config.yaml" --out "$d/registration" --overwrite --quiet > /dev/null
  e=$("$C3REG" evaluate "$d/registration/result.yaml" --gt "$seq/gt.yaml" --initial)
  val() { echo "$e" | awk -v k="$1:" '$1 == k {print $2}'; }
  evals=$(awk '/^evaluations:/ {print $2}' "$d/registration/result.yaml")
  wall=$(awk '/^wall_time_s:/ {printf "%.1f", $2}' "$d/registration/result.yaml")
  row="$seed $(val initial_rotation_error_deg) $(val initial_translation_error_mm) $(val rotation_error_deg) $(val translation_error_mm) $evals $wall"
  rows+=("$row")
  printf "%-5s %10s %10s %10s %10s %8s %8s\n" $row
done
printf "%s\n" "${rows[@]}" | awk '{r+=$4; t+=$5; if ($4>rm) rm=$4; if ($5>tm) tm=$5; w+=$7; n++}
  END {printf "mean  rotation %.3f deg (max %.3f), translation %.3f mm (max %.3f), registration %.1f s, over %d seeds\n", r/n, rm, t/n, tm, w/n, n}'
