#!/usr/bin/env bash
# Speed of `pcr ik --poses` with --jobs 1 against --jobs 2 (docs/performance.md).
#
#   scripts/bench_jobs.sh [ROWS]    default 20000 poses
#
# The poses go four times round the paper's helix (radius 0.25 m, z from
# 0.4 to 0.55 m, zero orientation; about 0.3 mm apart at 20,000 rows).
# Prints the wall time of each run (output to /dev/null, so that the disk
# does not count) and the speed-up; then checks that the two CSVs agree to
# 1e-9 (K and the stability margin relative to the largest entry of K;
# iterations and residual_norm left out; needs python3), keeping them in
# target/bench_jobs/. Uses hyperfine if installed (best of 5 runs after a
# warm-up), else the best of 5 plain timings. Run it on a quiet machine
# (`uptime`): the speed-up needs both cores.
set -euo pipefail
cd "$(dirname "$0")/.."
rows=${1:-20000}
out=target/bench_jobs
mkdir -p "$out"
cargo build --release --quiet --bin pcr
pcr=target/release/pcr

awk -v n="$rows" 'BEGIN {
  pi = atan2(0, -1); print "x,y,z,roll,pitch,yaw"
  for (k = 0; k < n; k++) {
    t = k / (n - 1); a = 8 * pi * t
    printf "%.17g,%.17g,%.17g,0,0,0\n", 0.25 * cos(a), 0.25 * sin(a), 0.4 + 0.15 * t
  }
}' > "$out/helix.csv"

echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "batch: $rows poses along the helix ($out/helix.csv)"

best=()
if command -v hyperfine > /dev/null; then
  hyperfine --warmup 1 --runs 5 --export-json "$out/hyperfine.json" \
    -n "jobs 1" "$pcr ik --poses $out/helix.csv --jobs 1 > /dev/null" \
    -n "jobs 2" "$pcr ik --poses $out/helix.csv --jobs 2 > /dev/null"
  read -r -a best < <(awk '/"min"/ { gsub(/[",]/, "", $2); printf "%s ", $2 } END { print "" }' "$out/hyperfine.json")
else
  for jobs in 1 2; do
    min=
    for _ in 1 2 3 4 5; do
      t0=$(date +%s.%N)
      "$pcr" ik --poses "$out/helix.csv" --jobs "$jobs" > /dev/null
      t=$(echo "$(date +%s.%N) - $t0" | bc)
      if [ -z "$min" ] || [ "$(echo "$t < $min" | bc)" = 1 ]; then min=$t; fi
    done
    best+=("$min")
  done
fi

awk -v a="${best[0]}" -v b="${best[1]}" -v n="$rows" 'BEGIN {
  printf "best of 5: --jobs 1 %.3f s (%.0f rows/s), --jobs 2 %.3f s (%.0f rows/s): speed-up %.2fx\n",
    a, n / a, b, n / b, a / b
}'

# The two outputs give the same answers.
for jobs in 1 2; do "$pcr" ik --poses "$out/helix.csv" --jobs "$jobs" > "$out/jobs$jobs.csv"; done
python3 - "$out/jobs1.csv" "$out/jobs2.csv" <<'PY'
import csv, math, sys
serial, parallel = (list(csv.reader(open(f))) for f in sys.argv[1:3])
head = serial[0]
assert head == parallel[0] and len(serial) == len(parallel), "different shapes"
worst, where = 0.0, "-"
for k, (a, b) in enumerate(zip(serial[1:], parallel[1:]), 1):
    a, b = [float(x) for x in a], [float(x) for x in b]
    kmax = max([1.0] + [abs(x) for n, x in zip(head, a) if n.startswith("K[")])
    for n, x, y in zip(head, a, b):
        if n in ("iterations", "residual_norm") or (math.isnan(x) and math.isnan(y)):
            continue
        stiff = n.startswith("K[") or n == "stability_margin"
        scale = kmax if stiff else max(1.0, abs(x), abs(y))
        d = abs(x - y) / scale if not (math.isnan(x) or math.isnan(y)) else math.inf
        if d > worst:
            worst, where = d, f"{n}, row {k}"
print(f"largest difference --jobs 2 vs --jobs 1: {worst:.2e} ({where}); limit 1e-9")
sys.exit(worst > 1e-9)
PY
