#!/usr/bin/env bash
# Till's CSG speed benchmark on the `csg_benchmark` robot, as one batch of
# `pcr ik --poses` on one thread, with the checks off and on
# (docs/performance.md, "The CSG benchmark").
#
#   scripts/bench_zigzag.sh [RUNS] [ROD_STEPS]    default 5 runs, 8 steps
#
# The poses (Till's zigzag, docs/performance.md): the start pose
# p = (0, 0.02, 0.48) m, R = I, no load, then 50,000 steps of a zigzag:
# for k = 0 .. 49,999, y and z both +1 mm if k mod 200 < 100, else both
# -1 mm, each from the pose before: 50,001 rows, the first solved cold,
# every later one warm from the row before.
#
# Four runs of the batch, each the whole process with every output
# written to a file:
#   - `--checks off` on a fixed grid of ROD_STEPS steps per rod (the
#     preset with `solver.rod_steps` set, target/bench_zigzag/grid.json):
#     without the error estimate an automatic grid is not refined;
#   - `--checks on` on the same grid;
#   - `--checks on` on the preset itself (the automatic grid);
#   - `--checks off --accuracy 1e-9` on the preset: the error estimate
#     that the accuracy needs, and the automatic grid, without the
#     stability test.
# Prints the CPU, the load average, and of each run the wall time, per row
# and in rows a second, and the CPU time (user + system) per row. Then
# checks that every row converged, that the checked rows are stable, that
# every error estimate is under 1e-9, and that the q of the two runs on the
# fixed grid are within 1e-9 m of those of a grid four times as fine
# (checks off; its own error is 4^8 times smaller); prints how far each
# run's q is from it (needs python3). Keeps the CSVs in
# target/bench_zigzag/. Uses hyperfine if installed (best of RUNS after a
# warm-up), else the best of RUNS plain timings. Run it on a quiet machine
# (`uptime`).
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-5}
steps=${2:-8}
out=target/bench_zigzag
mkdir -p "$out"
cargo build --release --quiet --bin pcr
pcr=target/release/pcr

python3 - > "$out/zigzag.csv" <<'PY'
y, z = 0.02, 0.48
print("x,y,z,roll,pitch,yaw")
print(f"0,{y!r},{z!r},0,0,0")
for k in range(50_000):
    d = 1e-3 if k % 200 < 100 else -1e-3
    y += d
    z += d
    print(f"0,{y!r},{z!r},0,0,0")
PY
rows=$(( $(wc -l < "$out/zigzag.csv") - 1 ))
grid() {
  "$pcr" robot show csg_benchmark | python3 -c '
import json, sys
d = json.load(sys.stdin)
d["solver"]["rod_steps"] = int(sys.argv[1])
print(json.dumps(d, indent=2))' "$1"
}
grid "$steps" > "$out/grid.json"
grid $((4 * steps)) > "$out/fine.json"

# The runs: name, output file, and the arguments of pcr.
names=("checks off, $steps steps" "checks on, $steps steps" "checks on, automatic grid"
  "checks off, accuracy 1e-9")
files=(off_grid on_grid on_auto off_accuracy)
args=("--robot $out/grid.json ik --checks off" "--robot $out/grid.json ik --checks on"
  "--robot csg_benchmark ik --checks on" "--robot csg_benchmark ik --checks off --accuracy 1e-9")
fixed=2 # the first two are on the fixed grid
batch=(--poses "$out/zigzag.csv" --jobs 1)
# shellcheck disable=SC2086 # the arguments of a run are split on blanks
run() { "$pcr" ${args[$1]} "${batch[@]}"; }

field() { lscpu | sed -n "s/^$1: *//p" | head -1; }
simd=$(grep -o -w -m1 avx512f /proc/cpuinfo || grep -o -w -m1 avx2 /proc/cpuinfo || echo "no avx2")
echo "cpu: $(field 'Model name'), family $(field 'CPU family'), model $(field Model), $simd, $(nproc) cores"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "batch: $rows poses ($out/zigzag.csv), --jobs 1"

# Per run the best wall time and the best CPU time (user + system: the
# time on a core, which other load on a shared machine stretches less).
best=() cpu=()
if command -v hyperfine > /dev/null; then
  commands=()
  for i in "${!names[@]}"; do
    commands+=(-n "${names[$i]}" "$pcr ${args[$i]} ${batch[*]} > $out/timed.csv")
  done
  hyperfine --warmup 1 --runs "$runs" -i --export-json "$out/hyperfine.json" "${commands[@]}"
  read -r -a best < <(python3 -c '
import json, sys
print(*(min(r["times"]) for r in json.load(open(sys.argv[1]))["results"]))' "$out/hyperfine.json")
  read -r -a cpu < <(python3 -c '
import json, sys
print(*(r["user"] + r["system"] for r in json.load(open(sys.argv[1]))["results"]))' "$out/hyperfine.json")
else
  for i in "${!names[@]}"; do
    min= min_cpu=
    for _ in $(seq "$runs"); do
      # shellcheck disable=SC2086
      /usr/bin/time -f "%e %U %S" -o "$out/time.txt" "$pcr" ${args[$i]} "${batch[@]}" \
        > "$out/timed.csv" 2> /dev/null || true
      read -r t u sy < <(tail -1 "$out/time.txt")
      c=$(echo "$u + $sy" | bc)
      if [ -z "$min" ] || [ "$(echo "$t < $min" | bc)" = 1 ]; then min=$t; fi
      if [ -z "$min_cpu" ] || [ "$(echo "$c < $min_cpu" | bc)" = 1 ]; then min_cpu=$c; fi
    done
    best+=("$min") cpu+=("$min_cpu")
  done
fi
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
label=$([ -n "$(command -v hyperfine)" ] && echo "best of $runs (cpu: mean)" || echo "best of $runs")
for i in "${!names[@]}"; do
  awk -v t="${best[$i]}" -v c="${cpu[$i]}" -v n="$rows" -v l="$label" -v name="${names[$i]}" 'BEGIN {
    printf "%s, %-27s wall %7.3f s, %6.1f us a row, %6.0f rows/s; cpu %7.3f s, %6.1f us a row\n",
      l, name ":", t, 1e6 * t / n, n / t, c, 1e6 * c / n
  }'
done

# Every row converged; the checked ones are stable; every error estimate
# is under 1e-9; the fixed-grid runs' q are within 1e-9 m of a grid 4
# times finer.
status=0
for i in "${!names[@]}"; do
  run "$i" > "$out/${files[$i]}.csv" 2> "$out/${files[$i]}.err" || status=1
done
"$pcr" --robot "$out/fine.json" ik --checks off --columns q,converged "${batch[@]}" \
  > "$out/fine.csv" 2> "$out/fine.err" || status=1
python3 - "$out" "$fixed" "${files[@]}" <<'PY' || status=1
import csv, math, sys
out, fixed, names = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
runs = {n: list(csv.DictReader(open(f"{out}/{n}.csv"))) for n in names}
fine = list(csv.DictReader(open(f"{out}/fine.csv")))
ok = all(r["converged"] == "1" for r in fine)
q = [f"q[{k}]" for k in range(1, 7)]
for k, (n, rows) in enumerate(runs.items()):
    converged = sum(r["converged"] == "1" for r in rows)
    line = f"{n}: {converged} of {len(rows)} rows converged"
    ok &= converged == len(rows)
    if any(r["stable"] for r in rows):
        stable = sum(r["stable"] == "1" for r in rows)
        line += f", {stable} stable"
        ok &= stable == len(rows)
    estimates = [float(r["error_estimate"]) for r in rows if r["error_estimate"]]
    if estimates:
        line += f", largest error estimate {max(estimates):.2e}"
        ok &= max(estimates) < 1e-9
    both = [(x, y) for x, y in zip(rows, fine) if x["converged"] == y["converged"] == "1"]
    dq = max((abs(float(x[c]) - float(y[c])) for x, y in both for c in q), default=math.nan)
    line += f"; q at most {dq:.2e} m from the grid 4 times finer"
    if k < fixed:
        ok &= dq < 1e-9
    print(line)
sys.exit(not ok)
PY
exit $status
