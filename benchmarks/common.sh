# Sourced by the benchmark scripts: the program, a work folder for cached inputs, and the header every benchmark
# prints so its figures always come with the machine and the build they were measured on.
# In: BUILD (build folder), WORK (work folder). Out: C3REG.
#
# C3REG is a copy of the build, installed into a folder of this script's own for as long as it runs (14 MB, a
# fraction of a second). A batch of registrations runs for hours, and a rebuild meanwhile (each commit changes
# version.h, so the next build relinks c3reg and every plugin) would fail its later runs with "Permission denied" or
# mix two builds in one table. The copy is relocatable: c3reg finds its core library and plugins beside itself.
PROGRAM_COPY=$(mktemp -d "${TMPDIR:-/tmp}/c3reg-program.XXXXXX")
trap 'rm -rf "$PROGRAM_COPY"' EXIT
cmake --install "$BUILD" --prefix "$PROGRAM_COPY" > /dev/null
C3REG="$PROGRAM_COPY/bin/c3reg"
mkdir -p "$WORK"
bench_header() {
  echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "== c3reg: $("$C3REG" --version)"
}
# The value of the first unindented "KEY: value" line on stdin (c3reg evaluate's output, result.yaml's top-level
# scalars; a stage's own wall_time_s is indented). Exported, for the runs that xargs starts in subshells.
key_value() { awk -v k="$1: " 'index($0, k) == 1 {print $2; exit}'; }
export -f key_value
# An awk function the summaries share: median(g, a, n) of a[g, 1] .. a[g, n] (an insertion sort: a few runs per group).
# Prepend it to an awk program: awk "$AWK_MEDIAN"' ...'.
AWK_MEDIAN='function median(g, a, n,   i, j, t, v) { for (i = 1; i <= n; i++) v[i] = a[g, i]
    for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (v[j] < v[i]) { t = v[i]; v[i] = v[j]; v[j] = t }
    return n % 2 ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2 }
'
