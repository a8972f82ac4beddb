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
bench_header
echo "trajectory $TRAJECTORY, $FRAMES frames, default registration config written by c3reg synth sequence"
printf "%-5s %10s %10s %10s %10s %8s %8s\n" seed rot0_deg trans0_mm rot_deg trans_mm evals wall_s
rows=()
for seed in $SEEDS; do
  d="$WORK/seed$seed"
  [ -f "$d/phantom.obj" ] || { mkdir -p "$d"; "$C3REG" synth phantom --out "$d/phantom.obj" --seed "$seed" > /dev/null; }
  [ -f "$d/sequence/gt.yaml" ] || "$C3REG" synth sequence --mesh "$d/phantom.obj" --trajectory "$TRAJECTORY" \
      --frames "$FRAMES" --seed "$seed" --out "$d/sequence" > /dev/null
  "$C3REG" register "$d/sequence/config.yaml" --out "$d/registration" --overwrite --quiet > /dev/null
  e=$("$C3REG" evaluate "$d/registration/result.yaml" --gt "$d/sequence/gt.yaml" --initial)
  val() { echo "$e" | awk -v k="$1:" '$1 == k {print $2}'; }
  evals=$(awk '/^evaluations:/ {print $2}' "$d/registration/result.yaml")
  wall=$(awk '/^wall_time_s:/ {printf "%.1f", $2}' "$d/registration/result.yaml")
  row="$seed $(val initial_rotation_error_deg) $(val initial_translation_error_mm) $(val rotation_error_deg) $(val translation_error_mm) $evals $wall"
  rows+=("$row")
  printf "%-5s %10s %10s %10s %10s %8s %8s\n" $row
done
printf "%s\n" "${rows[@]}" | awk '{r+=$4; t+=$5; if ($4>rm) rm=$4; if ($5>tm) tm=$5; w+=$7; n++}
  END {printf "mean  rotation %.3f deg (max %.3f), translation %.3f mm (max %.3f), registration %.1f s, over %d seeds\n", r/n, rm, t/n, tm, w/n, n}'
