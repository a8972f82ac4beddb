#!/usr/bin/env bash
# Ground-truth rendering speed (never asserted as a test): `c3reg rendergt` frames per second with every output, at
# 1350x1080 on a phantom of about 10^6 triangles, once with C3VD's files only and once with --exr as well.
# Prints each figure with the machine. Usage: benchmarks/rendergt.sh [BUILD_DIR] [FRAMES]
set -euo pipefail
BUILD=${1:-build}
FRAMES=${2:-60}
WORK=${BENCH_WORK:-$BUILD/bench-data}
source "$(dirname "$0")/common.sh"
[ "${BENCH_HEADER:-yes}" = no ] || bench_header
[ -f "$WORK/phantom_1M.obj" ] || "$C3REG" synth phantom --out "$WORK/phantom_1M.obj" --seed 1 --length 450
SEQ="$WORK/sequence_1M_$FRAMES"
[ -f "$SEQ/gt.yaml" ] || "$C3REG" synth sequence --mesh "$WORK/phantom_1M.obj" --trajectory moderate --frames "$FRAMES" \
  --seed 3 --out "$SEQ" --overwrite > /dev/null
for extra in "" "--exr"; do
  echo "== rendergt $FRAMES frames, 1350x1080, $(grep -c '^f ' "$WORK/phantom_1M.obj") triangles ${extra:-(C3VD files)}"
  "$C3REG" rendergt "$SEQ/config.yaml" --transform "$SEQ/gt.yaml" --out "$WORK/rendergt" --overwrite $extra \
    | grep -E "frames in|wrote"
  # The frames' own files; the coverage mesh (OBJ + PLY) comes once a sequence.
  echo "frame_files_mb_per_frame: $(du -cb "$WORK"/rendergt/[0-9]*_* | tail -n 1 | cut -f1 | awk -v n="$FRAMES" '{ printf "%.1f", $1 / 1e6 / n }')"
  echo "coverage_files_mb: $(du -cb "$WORK"/rendergt/coverage* | tail -n 1 | cut -f1 | awk '{ printf "%.1f", $1 / 1e6 }')"
  rm -rf "$WORK/rendergt"
done
