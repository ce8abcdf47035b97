#!/usr/bin/env bash
# The 1 kHz jitter benchmark: cyclictest (Debian's rt-tests; the OS's own wake-up latency) and
# bmds_can_jitter (our loop: wake-up latency, cycle work, overruns) on this machine, one after
# the other in the same run, printed side by side.
#   usage: run_jitter_benchmark.sh BMDS_CAN_JITTER [DURATION_S (default 10; use 60)]
set -euo pipefail
bench=${1:?usage: run_jitter_benchmark.sh path/to/bmds_can_jitter [DURATION_S]}
seconds=${2:-10}
loops=$((seconds * 1000))
echo "== $(uname -sr), $(nproc) CPUs, ${seconds} s per measurement, 1 kHz =="
if command -v cyclictest > /dev/null; then
  # -m mlockall, -p80 SCHED_FIFO, -i1000 us interval (clock_nanosleep), -h histogram (us).
  hist=$(mktemp)
  if cyclictest -m -p 80 -i 1000 -t 1 -l "$loops" -q -h 20000 > "$hist" 2>&1; then
    awk -v loops="$loops" '
      /^[0-9]+ [0-9]+$/ { n = $2 + 0; for (i = 0; i < n; i++) v[c++] = $1 + 0 }
      /# Max Latencies:/ { max = $4 + 0 }
      /# Histogram Overflows:/ { over = $4 + 0 }
      END {
        if (c == 0) { print "cyclictest: no samples"; exit }
        printf "%-26s %9s %9s %9s %9s\n", "", "p50.us", "p99.us", "max.us", "overflows"
        printf "%-26s %9d %9d %9d %9d\n", "cyclictest (OS baseline)", v[int(c * 0.50)],
               v[int(c * 0.99)], max, over
      }' "$hist"
  else
    echo "cyclictest failed:"; tail -5 "$hist"
  fi
  rm -f "$hist"
else
  echo "cyclictest not installed (apt-get install rt-tests)"
fi
"$bench" --duration-s "$seconds"
