#!/usr/bin/env bash
# Speed of the batch mode, `pcr ik --poses`, with --jobs 1 against the
# default --jobs (all cores) (docs/performance.md).
#
#   scripts/bench_jobs.sh [PASSES]    default 10 passes, 5,000 poses
#
# The poses are the paper's helix of python/pcr_studies/reference_paths.json
# at its 500 samples (s = k / 499), run back and forth PASSES times (about
# 3 mm apart). Prints the wall time of each run of the whole process with
# the output written to a file, per row, and the speed-up; then checks that
# the two CSVs agree to 1e-9 (K and the stability margin relative to the
# largest entry of K; iterations and residual_norm left out; needs
# python3), keeping them in target/bench_jobs/. Uses hyperfine if
# installed (best of 5 runs after a warm-up), else the best of 5 plain
# timings. Run it on a quiet machine (`uptime`): the speed-up needs every
# core.
set -euo pipefail
cd "$(dirname "$0")/.."
passes=${1:-10}
out=target/bench_jobs
mkdir -p "$out"
cargo build --release --quiet --bin pcr
pcr=target/release/pcr

python3 - "$passes" > "$out/helix.csv" <<'PY'
import json, math, sys
passes = int(sys.argv[1])
path = json.load(open("python/pcr_studies/reference_paths.json"))["paths"]["helix"]
n = path["samples"]
print("x,y,z,roll,pitch,yaw")
for r in range(passes):
    for k in range(n):
        s = (k if r % 2 == 0 else n - 1 - k) / (n - 1)
        a = 2 * math.pi * path["turns"] * s
        z = path["z_start"] + (path["z_end"] - path["z_start"]) * s
        print(f"{path['radius'] * math.cos(a)!r},{path['radius'] * math.sin(a)!r},{z!r},0,0,0")
PY
rows=$(( $(wc -l < "$out/helix.csv") - 1 ))
jobs=$(nproc)

echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "batch: $rows poses, the helix $passes times back and forth ($out/helix.csv); default --jobs $jobs"

best=()
if command -v hyperfine > /dev/null; then
  hyperfine --warmup 1 --runs 5 --export-json "$out/hyperfine.json" \
    -n "jobs 1" "$pcr ik --poses $out/helix.csv --jobs 1 > $out/timed.csv" \
    -n "jobs $jobs" "$pcr ik --poses $out/helix.csv > $out/timed.csv"
  read -r -a best < <(awk '/"min"/ { gsub(/[",]/, "", $2); printf "%s ", $2 } END { print "" }' "$out/hyperfine.json")
else
  for j in 1 "$jobs"; do
    min=
    for _ in 1 2 3 4 5; do
      t0=$(date +%s.%N)
      "$pcr" ik --poses "$out/helix.csv" --jobs "$j" > "$out/timed.csv"
      t=$(echo "$(date +%s.%N) - $t0" | bc)
      if [ -z "$min" ] || [ "$(echo "$t < $min" | bc)" = 1 ]; then min=$t; fi
    done
    best+=("$min")
  done
fi

awk -v a="${best[0]}" -v b="${best[1]}" -v n="$rows" -v j="$jobs" 'BEGIN {
  printf "best of 5: --jobs 1 %.3f s (%.1f us a row), --jobs %d %.3f s (%.1f us a row): speed-up %.2fx\n",
    a, 1e6 * a / n, j, b, 1e6 * b / n, a / b
}'

# The two outputs give the same answers.
"$pcr" ik --poses "$out/helix.csv" --jobs 1 > "$out/jobs1.csv"
"$pcr" ik --poses "$out/helix.csv" > "$out/jobs_default.csv"
python3 - "$out/jobs1.csv" "$out/jobs_default.csv" <<'PY'
import csv, math, sys
serial, parallel = (list(csv.reader(open(f))) for f in sys.argv[1:3])
head = serial[0]
assert head == parallel[0] and len(serial) == len(parallel), "different shapes"
worst, where = 0.0, "-"
for k, (a, b) in enumerate(zip(serial[1:], parallel[1:]), 1):
    num = lambda row: [float(x) if x else math.nan for x in row[:-1]]  # no `message`
    a, b = num(a), num(b)
    kmax = max([1.0] + [abs(x) for n, x in zip(head, a) if n.startswith("K[")])
    for n, x, y in zip(head, a, b):
        if n in ("iterations", "residual_norm") or (math.isnan(x) and math.isnan(y)):
            continue
        stiff = n.startswith("K[") or n == "stability_margin"
        scale = kmax if stiff else max(1.0, abs(x), abs(y))
        d = abs(x - y) / scale if not (math.isnan(x) or math.isnan(y)) else math.inf
        if d > worst:
            worst, where = d, f"{n}, row {k}"
print(f"largest difference default --jobs vs --jobs 1: {worst:.2e} ({where}); limit 1e-9")
sys.exit(worst > 1e-9)
PY
