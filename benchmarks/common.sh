# Sourced by the benchmark scripts: the program, a work folder for cached inputs, and the header every benchmark
# prints so its figures always come with the machine and the build they were measured on.
# In: BUILD (build folder), WORK (work folder). Out: C3REG.
C3REG="$BUILD/bin/c3reg"
mkdir -p "$WORK"
bench_header() {
  echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "== c3reg: $("$C3REG" --version)"
}
