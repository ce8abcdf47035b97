#!/usr/bin/env bash
# ctest katana_sim_plots: bmds_katana_sim --plots writes its gnuplot figures (non-empty PNGs)
# and their data next to the trace. Short runs of the linear baseline (no training needed);
# the baseline cuts through the box, so the simulator's exit status 1 (a run failed its
# checks) is expected and only 2 (bad input, or gnuplot failed) counts as an error here. The
# summary states the largest commanded joint acceleration against the demos' largest.
set -uo pipefail
demos_bin=$1 sim_bin=$2 out=$3
rm -rf "$out" && mkdir -p "$out" || exit 1
"$demos_bin" --out "$out/demos.csv" --count 3 --seed 4 >/dev/null || exit 1
"$sim_bin" --demos "$out/demos.csv" --random-starts 1 --duration-s 2 \
  --trace "$out/katana_trace.log" --plots "$out/katana" >"$out/sim.out"
status=$?
cat "$out/sim.out"
if [ "$status" -gt 1 ]; then echo "FAIL: bmds_katana_sim exited with $status"; exit 1; fi
grep -q "^plots (gnuplot): $out/katana_joints.png $out/katana_tool_path.png" "$out/sim.out" ||
  { echo "FAIL: no 'plots (gnuplot):' line naming the figures"; exit 1; }
grep -Eq "^summary: largest commanded joint acceleration [0-9.]+ rad/s\^2 = [0-9.]+ x the demos' largest \([0-9.]+ rad/s\^2\)$" "$out/sim.out" ||
  { echo "FAIL: no commanded-acceleration summary"; exit 1; }
for f in katana_joints.png katana_tool_path.png; do
  [ -s "$out/$f" ] || { echo "FAIL: $out/$f missing or empty"; exit 1; }
  # PNG signature: \x89 P N G
  [ "$(head -c 4 "$out/$f" | od -An -tx1 | tr -d ' \n')" = 89504e47 ] ||
    { echo "FAIL: $out/$f is not a PNG"; exit 1; }
done
# Run 1 sampled every 10 ms for 2 s: 200 rows of t + 6 angles + 6 references.
rows=$(awk 'NF == 13' "$out/katana_joints.dat" | wc -l)
[ "$rows" -eq 200 ] || { echo "FAIL: katana_joints.dat has $rows rows of 13 columns, not 200"; exit 1; }
# Tool paths: 4 runs (3 demo starts + 1 random) x 200 samples.
points=$(awk 'NF == 3' "$out/katana_tool_paths.dat" | wc -l)
[ "$points" -eq 800 ] || { echo "FAIL: katana_tool_paths.dat has $points points, not 800"; exit 1; }
echo "katana plots OK: $(stat -c %s "$out/katana_joints.png") and $(stat -c %s "$out/katana_tool_path.png") bytes"
