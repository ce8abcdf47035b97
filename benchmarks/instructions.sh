#!/usr/bin/env bash
# Instructions per evaluation of Eq. 10 (deterministic build) counted by callgrind, one count
# per state, and the spread max/median over the states: the runtime should cost about the same
# wherever the robot is. Usage: benchmarks/instructions.sh [BUILD_DIR] [STATES]
# (BUILD_DIR defaults to build/release; the instruction_probe target must be built). With
# BMDS_BENCH_USER=1 it also counts the model configured with -DBMDS_BENCH_MODEL=...
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build/release}"
states="${2:-200}"
probe="$build/benchmarks/instruction_probe"
[ -x "$probe" ] || { echo "instructions.sh: build the instruction_probe target first ($probe)" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "instructions.sh: valgrind is not installed" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
printf "%-9s %-8s %7s %7s %7s %7s %7s\n" model build states min median max max/med
models="chain2 chain2f chain6 chain6f${BMDS_BENCH_USER:+ user userf}"
for build in board release; do
for model in $models; do
  valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file="$work/$model.%p" \
    "$probe" "$model" "$build" "$states" >/dev/null 2>"$work/$model.log"
  # One dump per state; each dump's "totals:" line is its instruction count (Ir).
  cat "$work/$model".[0-9]* 2>/dev/null | awk '/^totals:/ {print $2}' | grep -v '^0$' | sort -n \
    > "$work/$model.counts" || true
  n=$(wc -l < "$work/$model.counts")
  [ "$n" -gt 0 ] || { echo "instructions.sh: no counts for $model (see $work/$model.log)" >&2; exit 1; }
  awk -v model="$model" -v build="$build" '{v[NR] = $1} END {
      med = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2;
      printf "%-9s %-8s %7d %7d %7d %7d %7.2f\n", model, build, NR, v[1], med, v[NR], v[NR] / med }' \
    "$work/$model.counts"
  rm -f "$work/$model".[0-9]*
done
done
