#!/usr/bin/env bash
# The measured run stage against the bare engine (issue 19's second goal: within 5% per grain-step). The same
# TIME sqrt(d/g) of the shipped 8000-grain flow (assets/reproduce/n8000.h5: kn 2e4, theta 20, the energy ledger
# on as by default) run twice from the same state: as a ramp stage at a constant kn (the engine stepping in
# chunks, nothing observed) and as the run stage (the bed observer, series.h5 with its ledger columns;
# checkpoints off). Both follow the same trajectory bit for bit (observing changes nothing), so the ratio of
# their rates, from summary.json, is the run stage's extra cost (and the ratio of the two processes' CPU seconds
# its extra CPU). The median of REPS interleaved pairs per thread count. Run it alone (the study paused).
#   bench/run_stage_cost.sh [TIME] [REPS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
time=${1:-4}
reps=${2:-3}
booming=${BOOMING:-$root/build/booming}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
scene() {  # scene THREADS STAGE: the scene file of one of the two runs
  local ramp=$time run="time = $time"
  [ "$2" = run ] && ramp=0
  [ "$2" = ramp ] && run="steps = 1"
  cat <<EOF
[scene]
name = "run-stage-cost"
[contact]
kn = 2e4
[integration]
threads = $1
[start]
from = "state"
file = "$root/assets/reproduce/n8000.h5"
stage = "$2"
[ramp]
time = $ramp
[run]
$run
[output]
checkpoint_interval = 100000
EOF
}
rate() {  # rate THREADS STAGE: that stage's grain-steps/s, and the process's CPU seconds (user + system)
  scene "$1" "$2" > "$work/scene.toml"
  rm -rf "$work/out"
  /usr/bin/time -o "$work/cpu" -f "%U %S" "$booming" run "$work/scene.toml" -o "$work/out" > /dev/null 2>&1
  python3 -c "import json, sys; print(next(s['grain_steps_per_second'] for s in json.load(open(sys.argv[1]))['stages'] if s['name'] == sys.argv[2]))" "$work/out/summary.json" "$2"
  awk '{print $1 + $2}' "$work/cpu"
}
# The wall clock of this shared machine drifts by a few % within minutes; the CPU seconds of the two processes
# (the same steps, the run's one extra step of the bare process aside) drift less: both are printed.
printf "%-8s %14s %14s %10s %10s\n" threads "bare (g-s/s)" "run (g-s/s)" "run cost" "CPU cost"
for threads in 1 2; do
  rows=()
  for rep in $(seq "$reps"); do
    read -r bare bareCpu < <(rate "$threads" ramp | paste -sd ' ')
    read -r run runCpu < <(rate "$threads" run | paste -sd ' ')
    rows+=("$bare $run $(python3 -c "print(f'{$bare / $run - 1:.4f} {$runCpu / $bareCpu - 1:.4f}')")")
  done
  read -r bare run cost _ <<<"$(printf "%s\n" "${rows[@]}" | sort -k3 -g | sed -n "$(( (reps + 1) / 2 ))p")"
  cpu=$(printf "%s\n" "${rows[@]}" | sort -k4 -g | sed -n "$(( (reps + 1) / 2 ))p" | cut -d' ' -f4)
  printf "%-8s %14.4g %14.4g %9.1f%% %9.1f%%\n" "$threads" "$bare" "$run" "$(python3 -c "print(100 * $cost)")" \
    "$(python3 -c "print(100 * $cpu)")"
done
