#!/usr/bin/env bash
# The measured run stage against the bare engine (issue 19's second goal: within 5% per grain-step). One
# `booming run` of the shipped 8000-grain flow (assets/reproduce/n8000.h5) at the paper's middle stiffness
# (kn 2e5, theta 20, the energy ledger on as by default): TIME sqrt(d/g) of ramp stage at a constant kn (the
# engine stepping in chunks, nothing observed) then TIME of run stage (the bed observer, series.h5 and its
# ledger columns, checkpoints off). Each stage's rate comes from summary.json; the ratio of the two is the
# run stage's extra cost: the median of REPS runs per thread count (each run's two stages measured minutes
# apart, so this shared machine's drift enters; the median, not the best). Run it alone (the study paused).
#   bench/run_stage_cost.sh [TIME] [REPS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
time=${1:-3}
reps=${2:-3}
booming=${BOOMING:-$root/build/booming}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf "%-8s %14s %14s %10s\n" threads "ramp (g-s/s)" "run (g-s/s)" "run cost"
for threads in 1 2; do
  rows=()
  for rep in $(seq "$reps"); do
    cat > "$work/scene.toml" <<EOF
[scene]
name = "run-stage-cost"
[integration]
threads = $threads
[start]
from = "state"
file = "$root/assets/reproduce/n8000.h5"
stage = "ramp"
[ramp]
time = $time
[run]
time = $time
[output]
checkpoint_interval = 100000
EOF
    rm -rf "$work/out"
    "$booming" run "$work/scene.toml" -o "$work/out" > /dev/null 2>&1
    line=$(python3 - "$work/out/summary.json" <<'PY'
import json, sys
stages = {s["name"]: s["grain_steps_per_second"] for s in json.load(open(sys.argv[1]))["stages"]}
print(f'{stages["ramp"]:.4g} {stages["run"]:.4g} {stages["ramp"] / stages["run"] - 1:.4f}')
PY
)
    rows+=("$line")
  done
  read -r ramp run cost <<<"$(printf "%s\n" "${rows[@]}" | sort -k3 -g | sed -n "$(( (reps + 1) / 2 ))p")"
  printf "%-8s %14s %14s %9.1f%%\n" "$threads" "$ramp" "$run" "$(python3 -c "print(100 * $cost)")"
done
