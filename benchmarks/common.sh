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
