#!/usr/bin/env bash
# The robustness protocol of issue 12: registrations from starts drawn uniformly within ±0.05 rad and ±4 mm per
# axis of the truth, about the centre of the seen region, with GAN-like target depth, K = 5, on phantoms with the
# held-out texture (every trajectory type) and on the two CT colons in data/gca-colon. For every run: the
# paper's equation-8 errors, mTRE (mean vertex displacement, which does not depend on the mesh's origin), whether
# the truth lies within the reported 3σ, and the verdict. Prints per group the number of runs, medians, the
# success rate (< 0.5 deg and < 0.5 mm mTRE), the 3σ coverage, and every failure with its verdict.
# Usage: benchmarks/robustness.sh [BUILD_DIR] [OUT_DIR]
#   SEEDS="1 2 3 4 5" MESHES="phantom transverse ascending" TRAJECTORIES="simple moderate complex"
#   FRAMES=100 SCALE=0.5 JOBS=2 SET="--set ..." (extra register overrides) SHARED=<data/gca-colon>
#   SYNTH="--edge-images" (extra synth sequence options; the sequences' folder names carry them, so sequences made
#   without them are not reused)
set -euo pipefail
BUILD=${1:-build}
OUT=${2:-$BUILD/robustness}
WORK=${ROBUSTNESS_WORK:-$BUILD/robustness-data}
source "$(dirname "$0")/common.sh"
SEEDS=${SEEDS:-1 2 3 4 5}
MESHES=${MESHES:-phantom transverse ascending}
TRAJECTORIES=${TRAJECTORIES:-simple moderate complex}
FRAMES=${FRAMES:-100}
SCALE=${SCALE:-0.5}
JOBS=${JOBS:-2}
SET=${SET:-}
SYNTH=${SYNTH:-}
SYNTH_TAG=$(printf '%s' "$SYNTH" | tr -c 'a-zA-Z0-9.' '_')
SHARED=${SHARED:-$(cd "$(dirname "$0")/.." && pwd)/data/gca-colon}
mkdir -p "$OUT"
C3REG=$(realpath "$C3REG")
export C3REG WORK OUT FRAMES SCALE SET SHARED SYNTH SYNTH_TAG

# One run: mesh kind, trajectory, seed -> one CSV row on stdout.
one_run() {
  local mesh=$1 traj=$2 seed=$3 obj centerline=""
  case $mesh in
    phantom) obj="$WORK/phantom-seed$seed.obj"
             [ -f "$obj" ] || "$C3REG" synth phantom --out "$obj" --seed "$seed" --length 200 > /dev/null ;;
    transverse) obj="$SHARED/transverse.obj"; centerline="--centerline $SHARED/transverse_centerline.txt" ;;
    ascending) obj="$SHARED/ascending.obj" ;;
    *) echo "robustness: unknown mesh kind '$mesh'" >&2; return 1 ;;
  esac
  local seq="$WORK/$mesh-$traj-${FRAMES}f-x$SCALE-seed$seed${SYNTH_TAG:+-$SYNTH_TAG}" run="$OUT/runs/$mesh-$traj-seed$seed"
  [ -f "$seq/gt.yaml" ] || "$C3REG" synth sequence --mesh "$obj" $centerline --trajectory "$traj" --frames "$FRAMES" \
      --scale "$SCALE" --seed "$seed" --texture heldout --perturb-rotation-deg 0,2.865 --perturb-translation-mm 0,4 \
      --perturb-about seen $SYNTH --out "$seq" > /dev/null
  mkdir -p "$OUT/runs"
  if ! "$C3REG" register "$seq/config.yaml" --out "$run" --overwrite --quiet --set threads=1 $SET > "$run.log" 2>&1; then
    echo "$mesh,$traj,$seed,,,,,,,,,,failed,register exited non-zero (see $run.log)"; return 0
  fi
  local e; e=$("$C3REG" evaluate "$run/result.yaml" --gt "$seq/gt.yaml" --initial)
  val() { key_value "$1" <<< "$e"; }
  local status findings wall
  status=$(awk '/^verdict:/ {v=1} v && /status:/ {print $2; exit}' "$run/result.yaml")
  findings=$(grep -o 'kind: [a-z_]*' "$run/result.yaml" | awk '{printf "%s%s", (n++ ? " " : ""), $2}')
  wall=$(printf "%.1f" "$(key_value wall_time_s < "$run/result.yaml")")
  echo "$mesh,$traj,$seed,$(val initial_rotation_error_deg),$(val initial_mtre_mean_mm),$(val rotation_error_deg),$(val translation_error_mm),$(val mtre_mean_mm),$(val mtre_max_mm),$(val max_error_in_sigma),$(val within_3_sigma),$wall,$status,$findings"
}
export -f one_run

bench_header
echo "== robustness: meshes [$MESHES], trajectories [$TRAJECTORIES], seeds [$SEEDS], $FRAMES frames at scale $SCALE, $JOBS runs at a time${SET:+, overrides: $SET}${SYNTH:+, synth: $SYNTH}"
header="mesh,trajectory,seed,start_deg,start_mtre_mm,rotation_deg,translation_mm,mtre_mm,mtre_max_mm,max_error_in_sigma,within_3_sigma,wall_s,verdict,findings"
for m in $MESHES; do for t in $TRAJECTORIES; do for s in $SEEDS; do echo "$m $t $s"; done; done; done |
  xargs -P "$JOBS" -L 1 bash -c 'one_run "$@"' _ > "$OUT/runs.unsorted"
{ echo "$header"; sort -t, -k1,1 -k2,2 -k3,3n "$OUT/runs.unsorted"; } > "$OUT/runs.csv"
rm -f "$OUT/runs.unsorted"
# Per group and overall: medians, success (< 0.5 deg and < 0.5 mm mTRE), 3σ coverage, failures named.
awk -F, "$AWK_MEDIAN"'NR > 1 {
    g = $1 "/" $2; n[g]++; N++
    rot[g, n[g]] = $6; mtre[g, n[g]] = $8
    ok = ($13 != "failed" && $6 < 0.5 && $8 < 0.5); succ[g] += ok; S += ok
    if ($11 == "true") { cov[g]++; C++ }
    if (!ok) fail[++F] = sprintf("  %s seed %s: %s deg, %s mm mTRE (start %s deg, %s mm); verdict %s [%s]", g, $3, $6, $8, $4, $5, $13, $14)
    if ($13 == "converged" && ($8 + 0 > $5 + 0)) { silent[++W] = sprintf("  %s seed %s", g, $3) }
  }
  END {
    printf "%-22s %5s %14s %14s %10s %12s\n", "group", "runs", "median_deg", "median_mtre_mm", "success", "within_3sigma"
    for (g in n) printf "%-22s %5d %14.4f %14.4f %9.0f%% %11.0f%%\n", g, n[g], median(g, rot, n[g]), median(g, mtre, n[g]), 100 * succ[g] / n[g], 100 * cov[g] / n[g]
    printf "all: %d runs, %d successes (%.0f%%), truth within 3 sigma in %d (%.0f%%)\n", N, S, 100 * S / N, C, 100 * C / N
    printf "failures (%d):\n", F; for (i = 1; i <= F; i++) print fail[i]
    printf "ended further from the truth than the start with verdict converged: %d\n", W; for (i = 1; i <= W; i++) print silent[i]
  }' "$OUT/runs.csv" | tee "$OUT/summary.txt"
