#!/usr/bin/env bash
# Where does the loss put its minimum? For each synthetic sequence and loss: one search of the finest stage only,
# started AT the ground truth in a box of the second stage's size (±ROT_BOUND rad, ±TRANS_BOUND mm). A loss whose
# minimum is the truth keeps it (the start is the best point it ever saw); one whose minimum lies elsewhere walks
# there. The distance it walks (degrees, mm mTRE) is the loss's bias at that stage: a floor under every full
# registration with that loss, which no search strategy can remove. A full registration that ends as far off as
# this probe failed because of the loss; one that ends further off failed in the search as well.
#
# With DEPTH=true the target depth is the true depth (c3reg rendergt through gt.yaml) instead of the sequence's
# GAN-like depth: what is left then is the loss's own bias, with nothing wrong in its input.
#
# Usage: benchmarks/loss_bias.sh BUILD_DIR OUT_DIR SEQUENCE_DIR...
#   LOSSES="edge_product edge_dice depth_gc"  DEPTH=gan|true  JOBS=2  SET="--set renderer=raster" (more overrides)
#   ROT_BOUND=0.025 TRANS_BOUND=1.875  OPTIMIZER="{plugin: cmaes, population: 12, sigma0: 0.3, tol_sigma: 0.005}"
set -euo pipefail
BUILD=${1:?usage: benchmarks/loss_bias.sh BUILD_DIR OUT_DIR SEQUENCE_DIR...}
OUT=${2:?usage: benchmarks/loss_bias.sh BUILD_DIR OUT_DIR SEQUENCE_DIR...}
shift 2
[ $# -gt 0 ] || { echo "loss_bias: give at least one synthetic sequence folder (with config.yaml and gt.yaml)" >&2; exit 2; }
LOSSES=${LOSSES:-edge_product edge_dice depth_gc}
DEPTH=${DEPTH:-gan}
JOBS=${JOBS:-2}
SET=${SET:-}
ROT_BOUND=${ROT_BOUND:-0.025}
TRANS_BOUND=${TRANS_BOUND:-1.875}
OPTIMIZER=${OPTIMIZER:-"{plugin: cmaes, population: 12, sigma0: 0.3, tol_sigma: 0.005}"}
case $DEPTH in gan|true) ;; *) echo "loss_bias: DEPTH must be gan or true, not '$DEPTH'" >&2; exit 2 ;; esac
for seq in "$@"; do
  for f in config.yaml gt.yaml; do
    [ -f "$seq/$f" ] || { echo "loss_bias: $seq/$f: missing (expected a folder that c3reg synth sequence wrote)" >&2; exit 1; }
  done
done
WORK=$OUT/work
source "$(dirname "$0")/common.sh"
mkdir -p "$OUT/runs"
C3REG=$(realpath "$C3REG")
export C3REG OUT WORK DEPTH SET ROT_BOUND TRANS_BOUND OPTIMIZER

# One probe: sequence folder, loss, the sequence's finest scale and its truth (no spaces) -> one CSV row on stdout.
one_probe() {
  local seq=$1 loss=$2 scale=$3 truth=$4 name; name=$(basename "$seq")
  local run="$OUT/runs/$name-$loss-$DEPTH" depth_set=()
  [ "$DEPTH" = true ] &&
    depth_set=(--set "depth_estimator={plugin: files, folder: $WORK/$name-true-depth, pattern: '%04d_depth.tiff'}")
  if ! "$C3REG" register "$seq/config.yaml" --out "$run" --overwrite --quiet --set threads=1 --set loss="$loss" \
       --set "sequence.initial_transform=$truth" --set "registration.scales=[$scale]" \
       --set "registration.rotation_bound_rad=$ROT_BOUND" --set "registration.translation_bound_mm=$TRANS_BOUND" \
       --set "optimizer=[$OPTIMIZER]" --set quality.frame_scores=false "${depth_set[@]}" $SET > "$run.log" 2>&1; then
    echo "$name,$loss,$DEPTH,$scale,,,,,,failed: register exited non-zero (see $run.log)"; return 0
  fi
  local e; e=$("$C3REG" evaluate "$run/result.yaml" --gt "$seq/gt.yaml")
  val() { key_value "$1" <<< "$e"; }
  local at_truth at_end wall
  at_truth=$(key_value loss_initial < "$run/result.yaml")
  at_end=$(key_value loss_final < "$run/result.yaml")
  wall=$(printf "%.1f" "$(key_value wall_time_s < "$run/result.yaml")")
  echo "$name,$loss,$DEPTH,$scale,$(val rotation_error_deg),$(val mtre_mean_mm),$at_truth,$at_end,$wall,"
}
export -f one_probe

bench_header
echo "== loss bias: losses [$LOSSES], $DEPTH target depth, $# sequences, box ±$ROT_BOUND rad ±$TRANS_BOUND mm${SET:+, overrides: $SET}"

# The true depth of every frame, once per sequence and before any probe reads it (rendergt resumes a folder it
# started, so a second run of this script renders nothing again).
if [ "$DEPTH" = true ]; then
  for seq in "$@"; do
    "$C3REG" rendergt "$seq/config.yaml" --transform "$seq/gt.yaml" --out "$WORK/$(basename "$(realpath "$seq")")-true-depth" \
      --quiet > /dev/null
  done
fi

# Per sequence, once: the truth in the config's own parametrization (gt.yaml's ground_truth_transform params), and
# the finest stage's scale (the last of the config as resolved: its own list, or the default).
for seq in "$@"; do
  truth=$(awk '/^ground_truth_transform:/ {g=1} g && /params:/ {sub(/.*params: */, ""); gsub(/ /, ""); print; exit}' "$seq/gt.yaml")
  scale=$("$C3REG" register "$seq/config.yaml" --dry-run $SET | awk '/^ *stage [0-9]+: scale/ {s=$4} END {sub(/,$/, "", s); print s}')
  for l in $LOSSES; do echo "$(realpath "$seq") $l $scale $truth"; done
done |
  xargs -P "$JOBS" -L 1 bash -c 'one_probe "$@"' _ > "$OUT/probes.unsorted"
{ echo "sequence,loss,depth,stage_scale,bias_rotation_deg,bias_mtre_mm,loss_at_truth,loss_at_end,wall_s,note"
  sort -t, -k2,2 -k1,1 "$OUT/probes.unsorted"; } > "$OUT/probes.csv"
rm -f "$OUT/probes.unsorted"
# Per loss: the median and largest bias, and how many probes walked 0.5 deg or 0.5 mm (the success criterion).
awk -F, "$AWK_MEDIAN"'NR > 1 && $10 == "" { n[$2]++; r[$2, n[$2]] = $5; m[$2, n[$2]] = $6
    if ($6 + 0 > mx[$2] + 0) mx[$2] = $6
    if ($5 >= 0.5 || $6 >= 0.5) bad[$2]++ }
  NR > 1 && $10 != "" { failed[$2]++ }
  END { printf "%-14s %6s %16s %18s %15s %14s %7s\n", "loss", "probes", "median_bias_deg", "median_bias_mtre_mm", "max_bias_mtre_mm", "walked_>=0.5", "failed"
    for (l in n) printf "%-14s %6d %16.4f %18.4f %15.4f %14d %7d\n", l, n[l], median(l, r, n[l]), median(l, m, n[l]), mx[l], bad[l], failed[l]
    for (l in failed) if (!(l in n)) printf "%-14s %6d %16s %18s %15s %14s %7d\n", l, 0, "-", "-", "-", "-", failed[l] }' "$OUT/probes.csv"
echo "per probe: $OUT/probes.csv"
