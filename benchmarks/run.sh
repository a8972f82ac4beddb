#!/usr/bin/env bash
# Speed benchmarks (never asserted as tests): one keyframe evaluation (render + edges + loss) at full and working
# resolution on a phantom of about 10^6 triangles, ground-truth frames per second (rendergt.sh), and a whole
# registration of a moderate synthetic sequence.
# Prints each figure with the machine. Usage: benchmarks/run.sh [BUILD_DIR]
set -euo pipefail
BUILD=${1:-build}
WORK=${BENCH_WORK:-$BUILD/bench-data}
source "$(dirname "$0")/common.sh"
bench_header
# 450 mm of our phantom is about 10^6 triangles (the size the issue's speed target names).
[ -f "$WORK/phantom_1M.obj" ] || "$C3REG" synth phantom --out "$WORK/phantom_1M.obj" --seed 1 --length 450
for scale in 1 0.5 0.25 0.125; do
  echo "== keyframe evaluation, scale $scale"
  "$C3REG" bench keyframe --mesh "$WORK/phantom_1M.obj" --scale "$scale" --repetitions 15
done
BENCH_HEADER=no "$(dirname "$0")/rendergt.sh" "$BUILD"
echo "== whole registration (moderate sequence, 1350x1080, default config)"
[ -f "$WORK/phantom.obj" ] || "$C3REG" synth phantom --out "$WORK/phantom.obj" --seed 2
[ -f "$WORK/sequence/gt.yaml" ] || "$C3REG" synth sequence --mesh "$WORK/phantom.obj" --trajectory moderate \
  --frames 100 --seed 2 --out "$WORK/sequence" --overwrite > /dev/null
start=$(date +%s.%N)
"$C3REG" register "$WORK/sequence/config.yaml" --out "$WORK/registration" --overwrite --quiet | tail -n 3
end=$(date +%s.%N)
awk -v a="$start" -v b="$end" 'BEGIN { printf "registration_wall_s: %.1f\n", b - a }'
"$C3REG" evaluate "$WORK/registration/result.yaml" --gt "$WORK/sequence/gt.yaml" --initial
