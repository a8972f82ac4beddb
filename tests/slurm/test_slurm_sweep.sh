#!/usr/bin/env bash
# c3reg sweep --slurm on a real single-node Slurm cluster (scripts/slurm-local.sh, started by the ctest fixture):
#   1. the quick Table 3 sweep, submitted: every run finishes, and runs.csv equals a local run of the same sweep
#      value for value (the registration is deterministic; only wall_time_s differs);
#   2. a second submission while the first is queued is refused;
#   3. a run that fails in its task is in runs.csv as failed, with its exit reason and log paths, and --status
#      names it; resubmitting after the cause is mended submits that run alone, and the sweep then finishes.
# usage: test_slurm_sweep.sh C3REG SLURM_DIR SOURCE_DIR
set -euo pipefail
c3reg=$1
slurm_dir=$2
src=$3
export SLURM_CONF=$slurm_dir/slurm.conf
work=$(mktemp -d /tmp/c3reg_slurm_XXXXXX)
trap 'rm -rf "$work"' EXIT
data=$work/data

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# Waits until none of the jobs in OUT/slurm/submissions.yaml' newest entry is queued (at most $2 s).
wait_for_submission() {
  local out=$1 limit=$2 ids
  ids=$(awk '/^- submission:/{s=""} /_job:/{gsub(/"/,"",$2); if ($2 != "") s=s" "$2} END{print s}' "$out/slurm/submissions.yaml")
  for ((t = 0; t < limit; t += 2)); do
    local left=0
    for id in $ids; do
      squeue --me -h -j "$id" -o '%i' 2>/dev/null | grep -q . && left=1
    done
    [ "$left" = 0 ] && return 0
    sleep 2
  done
  squeue --me || true
  fail "the jobs$ids of $out did not end within $limit s"
}

# runs.csv without its wall_time_s column (the one thing that differs between two runs of a sweep).
without_wall_time() {
  awk -F, 'NR==1{for (i = 1; i <= NF; i++) if ($i == "wall_time_s") w = i} {line = ""; for (i = 1; i <= NF; i++) if (i != w) line = line (i > 1 ? "," : "") $i; print line}' "$1"
}

sweep=$src/configs/paper/table3_losses.yaml
# A dry run prints the three scripts and writes nothing.
"$c3reg" sweep "$sweep" --quick --data "$data" --out "$work/slurm" --slurm --cpus-per-task 1 --dry-run >"$work/dry.txt"
grep -q "nothing was submitted or written" "$work/dry.txt" || fail "dry run: $(cat "$work/dry.txt")"
grep -q -- "--array=0-8" "$work/dry.txt" || fail "dry run shows no array of 9 registrations"
grep -q "afterok:<sequences job>" "$work/dry.txt" || fail "dry run: the registrations do not wait for the sequences"
[ ! -e "$work/slurm" ] || fail "the dry run wrote $work/slurm"

"$c3reg" sweep "$sweep" --quick --data "$data" --out "$work/slurm" --slurm --cpus-per-task 1 | tee "$work/submit.txt"
grep -q "submitted: sequences job" "$work/submit.txt" || fail "no submission"
# One submission at a time.
if "$c3reg" sweep "$sweep" --quick --data "$data" --out "$work/slurm" --slurm --cpus-per-task 1 >"$work/again.txt" 2>&1; then
  fail "a second submission beside a queued one was accepted"
fi
grep -q "still queued or running" "$work/again.txt" || fail "second submission: $(cat "$work/again.txt")"
"$c3reg" sweep "$work/slurm" --status
wait_for_submission "$work/slurm" 1500
"$c3reg" sweep "$work/slurm" --status | tee "$work/status.txt"
grep -q "9 runs: 9 done, 0 running, 0 queued, 0 failed, 0 without a result" "$work/status.txt" || fail "status after the sweep"
[ "$(grep -c ',ok,' "$work/slurm/runs.csv")" = 9 ] || fail "runs.csv: $(cat "$work/slurm/runs.csv")"
grep -q "as Slurm array tasks" "$work/slurm/summary.md" || fail "summary.md does not say how it ran"

# The same sweep here, on the sequences the Slurm job made: the same runs.csv but for the wall times.
"$c3reg" sweep "$sweep" --quick --data "$data" --out "$work/local" --jobs 2 --threads-per-run 1 >/dev/null
if ! diff <(without_wall_time "$work/slurm/runs.csv") <(without_wall_time "$work/local/runs.csv"); then
  fail "runs.csv of the Slurm submission differs from the local run's"
fi

# A run that fails in its task: the second sequence's target depth is gone.
seq=$data/moderate-30f-x0.2-heldout/seed101
cp -r "$seq" "$work/broken"
mv "$work/broken/depth" "$work/depth-kept"
mkdir "$work/broken/depth"
cat >"$work/two.yaml" <<YAML
name: two
sequences: [$seq/config.yaml, $work/broken/config.yaml]
set:
  registration.scales: [0.5]
  registration.write_overlays: false
  optimizer: {plugin: cmaes, population: 8, max_generations: 3}
seeds: [1]
YAML
"$c3reg" sweep "$work/two.yaml" --out "$work/two" --slurm --cpus-per-task 1 >/dev/null
wait_for_submission "$work/two" 600
grep -q ',ok,' "$work/two/runs.csv" || fail "two: the good run did not finish: $(cat "$work/two/runs.csv")"
failed_row=$(grep ',failed,' "$work/two/runs.csv") || fail "two: no failed row: $(cat "$work/two/runs.csv")"
for expect in "exit 1" "depth" "register.log" "slurm/logs/runs-"; do
  case "$failed_row" in *"$expect"*) ;; *) fail "two: the failed row lacks '$expect': $failed_row" ;; esac
done
"$c3reg" sweep "$work/two" --status | tee "$work/two-status.txt"
grep -q "2 runs: 1 done, 0 running, 0 queued, 1 failed" "$work/two-status.txt" || fail "two: status"
grep -q "failed: seq2-seed1: exit 1" "$work/two-status.txt" || fail "two: status does not name the failed run"
grep -q "resubmit" "$work/two-status.txt" || fail "two: status does not say how to resubmit"

# Mended and resubmitted: only the failed run is submitted, and the sweep finishes.
rmdir "$work/broken/depth"
mv "$work/depth-kept" "$work/broken/depth"
kept=$(md5sum <"$work/two/runs/seq1-seed1/registration/result.yaml")
"$c3reg" sweep "$work/two.yaml" --out "$work/two" --slurm --cpus-per-task 1 | tee "$work/resubmit.txt"
grep -q "2 runs (1 finished before); submission 2 to Slurm: 0 sequence tasks, 1 registration task" "$work/resubmit.txt" ||
  fail "resubmission: $(cat "$work/resubmit.txt")"
wait_for_submission "$work/two" 600
[ "$(grep -c ',ok,' "$work/two/runs.csv")" = 2 ] || fail "two after the resubmission: $(cat "$work/two/runs.csv")"
[ "$kept" = "$(md5sum <"$work/two/runs/seq1-seed1/registration/result.yaml")" ] || fail "two: the finished run was run again"
"$c3reg" sweep "$work/two" --status | grep -q "2 runs: 2 done" || fail "two: status after the resubmission"
echo "slurm sweep: all checks passed"
