#!/usr/bin/env bash
# The regression suite: accuracy (fixed synthetic sequences, seeds and starts: rotation and translation errors) and
# speed (one keyframe evaluation at full and working resolution, whole registrations, rendergt frames per second,
# BVH build time, with the mesh's triangle count and the machine's cores), written to one JSON file that
# `c3reg bench compare OLD.json NEW.json` compares. Never a test: run it on a quiet machine.
# Usage: benchmarks/suite.sh [BUILD_DIR] [OUT.json] [--quick]
#   full  (12 min on 2 cores): 3 moderate sequences of 100 frames at 1350x1080, keyframes at scales 1 and 1/8,
#         rendergt on 60 frames of a 10^6-triangle phantom;
#   quick (5 min): the first of those sequences only, 5 keyframe repetitions, rendergt on 10 frames.
#         (Lower resolutions make poor canaries: at 1/2 scale the roll about the lumen is barely constrained.)
#   Compare like with like: bench compare refuses two profiles.
set -euo pipefail
BUILD=${1:-build}
OUT=${2:-bench-results.json}
PROFILE=full
[ "${3:-}" = "--quick" ] && PROFILE=quick
WORK=${BENCH_WORK:-$BUILD/bench-data}
source "$(dirname "$0")/common.sh"
bench_header
if [ "$PROFILE" = quick ]; then
  SEEDS="1"; FRAMES=100; SCALE=1; REPS=5; GT_FRAMES=10
else
  SEEDS="1 2 3"; FRAMES=100; SCALE=1; REPS=15; GT_FRAMES=60
fi
figures=()
# fig NAME VALUE UNIT BETTER KIND [EXTRA_JSON_MEMBERS]
fig() { figures+=("    {\"name\": \"$1\", \"value\": $2, \"unit\": \"$3\", \"better\": \"$4\", \"kind\": \"$5\"${6:+, $6}}"); }
json_string() { printf '"%s"' "$(printf '%s' "$1" | sed 's/\\/\\\\/g; s/"/\\"/g')"; }

echo "== accuracy: seeds $SEEDS, $FRAMES frames at scale $SCALE"
acc=$(ACCURACY_WORK="$WORK/accuracy-$PROFILE" FRAMES=$FRAMES SCALE=$SCALE "$(dirname "$0")/accuracy.sh" "$BUILD" $SEEDS)
echo "$acc"
while read -r seed rot0 trans0 rot trans evals wall; do
  fig "accuracy.seed$seed.rotation_error_deg" "$rot" deg lower accuracy "\"start_deg\": $rot0"
  fig "accuracy.seed$seed.translation_error_mm" "$trans" mm lower accuracy "\"start_mm\": $trans0"
  fig "speed.registration_wall_s.seed$seed" "$wall" s lower speed "\"evaluations\": $evals, \"frames\": $FRAMES, \"scale\": $SCALE"
  fig "info.registration_evaluations.seed$seed" "$evals" count lower info
done < <(echo "$acc" | awk '$1 ~ /^[0-9]+$/')
read -r mean_rot mean_trans < <(echo "$acc" | awk '$1 ~ /^[0-9]+$/ {r += $4; t += $5; n++} END {printf "%.4f %.4f\n", r / n, t / n}')
fig accuracy.mean.rotation_error_deg "$mean_rot" deg lower accuracy
fig accuracy.mean.translation_error_mm "$mean_trans" mm lower accuracy

[ -f "$WORK/phantom_1M.obj" ] || "$C3REG" synth phantom --out "$WORK/phantom_1M.obj" --seed 1 --length 450 > /dev/null
for scale in 1 0.125; do
  echo "== keyframe evaluation, scale $scale"
  kf=$("$C3REG" bench keyframe --mesh "$WORK/phantom_1M.obj" --scale "$scale" --repetitions "$REPS")
  echo "$kf"
  val() { echo "$kf" | awk -v k="$1:" '$1 == k {print $2}'; }
  tri=$(val triangles)
  fig "speed.keyframe_eval_ms.scale_$scale" "$(val keyframe_eval_ms)" ms lower speed "\"triangles\": $tri"
  fig "speed.render_ms.scale_$scale" "$(val render_ms)" ms lower speed "\"triangles\": $tri"
  [ "$scale" = 1 ] && fig speed.bvh_build_ms "$(val bvh_build_ms)" ms lower speed "\"triangles\": $tri"
done

echo "== rendergt, $GT_FRAMES frames at 1350x1080"
SEQ="$WORK/sequence_1M_$GT_FRAMES"
[ -f "$SEQ/gt.yaml" ] || "$C3REG" synth sequence --mesh "$WORK/phantom_1M.obj" --trajectory moderate \
  --frames "$GT_FRAMES" --seed 3 --out "$SEQ" --overwrite > /dev/null
gt=$("$C3REG" rendergt "$SEQ/config.yaml" --transform "$SEQ/gt.yaml" --out "$WORK/rendergt-suite" --overwrite)
rm -rf "$WORK/rendergt-suite"
echo "$gt" | tail -n 2
fps=$(echo "$gt" | sed -n 's/.* frames in .* (\([0-9.]*\) frames\/s)$/\1/p' | tail -n 1)
fig speed.rendergt_fps "$fps" frames/s higher speed "\"frames\": $GT_FRAMES, \"triangles\": $tri"

{
  echo "{"
  echo "  \"c3reg_bench\": 1,"
  echo "  \"profile\": \"$PROFILE\","
  echo "  \"c3reg\": $(json_string "$("$C3REG" --version)"),"
  echo "  \"date_utc\": \"$(date -u +%Y-%m-%dT%H:%M:%SZ)\","
  echo "  \"machine\": {\"cores\": $(nproc), \"summary\": $(json_string "$(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(. /etc/os-release && echo "$PRETTY_NAME")")},"
  echo "  \"figures\": ["
  n=${#figures[@]}
  for i in "${!figures[@]}"; do
    [ "$i" -lt $((n - 1)) ] && echo "${figures[$i]}," || echo "${figures[$i]}"
  done
  echo "  ]"
  echo "}"
} > "$OUT.tmp"
mv "$OUT.tmp" "$OUT"
echo "wrote $OUT ($n figures, profile $PROFILE)"
