#!/usr/bin/env bash
# Speed against accuracy (issue: the trade, measured). Two workloads, each prepared once and then run for
# RECORD sqrt(d/g) (default 10) from the same state with one knob changed at a time:
#   oscillation  the paper's bed of 8000 grains at theta = 20, near the angle of repose, at kn = 2e5 (the
#                shipped steady state at kn = 2e4, ramped to 2e5 over 10 sqrt(d/g))
#   demo         the teaching demo (2400 grains, kn = 2e5, theta = 10: the stopped bed rings)
#   rest         the same bed set to theta = 0: at rest, it rings in its lowest mode with little else going on,
#                so its frequency is measured far more precisely than in a flowing or stopping bed
# Knobs: t_c/dt in {10, 20, 50, 100, 200} (both); the Verlet skin in {0.05, 0.1, 0.2, 0.4}, the energy ledger
# off, friction off (mu = 0) and the box (N = 600, 1200, 2400 at the same depth) for the demo. The reference
# is t_c/dt = 200 with the defaults. Errors of the mode frequency, its amplitude and the mean kinetic energy
# against the reference, the two-grain restitution against e_n, and the run stage's wall time:
# docs/accuracy/study.csv, docs/accuracy/study.md, docs/accuracy/study.png. Nothing else should run meanwhile.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
booming=${BOOMING:-$root/build/booming}
record=${RECORD:-10}
out=${OUT:-$root/recordings/accuracy}
docs=$root/docs/accuracy
mkdir -p "$out" "$docs"
run() {  # run NAME ARGS...: one point, skipped when done
  local name=$1
  shift
  if [ -f "$out/$name/analysis.json" ]; then return; fi
  rm -rf "$out/$name"
  "$booming" run "$@" --set integration.energy_audit=off -o "$out/$name" > "$out/$name.log" 2>&1 || { cat "$out/$name.log"; exit 1; }
  "$booming" analyse "$out/$name" > /dev/null 2>&1 || true
  echo "  $name: $(grep -o '"wall_seconds": [0-9.]*' "$out/$name/summary.json" | tail -1)"
}

# --- preparations -------------------------------------------------------------------------------------------
osc=(--set start.from=state --set start.file="$root/assets/reproduce/n8000.h5")
if [ ! -f "$out/prep-oscillation/state.h5" ]; then
  echo "preparing the oscillation bed (kn 2e4 -> 2e5 over 10 sqrt(d/g))"
  "$booming" run "$root/assets/reproduce/prepare-n8000.toml" "${osc[@]}" --set start.stage=ramp --set pour.kn=2e4 \
    --set contact.kn=2e5 --set ramp.time=10 --set run.steps=1 -o "$out/prep-oscillation" --force > "$out/prep-oscillation.log" 2>&1
fi
for n in 600 1200 2400; do
  if [ ! -f "$out/prep-demo-$n/state.h5" ]; then
    echo "preparing the teaching demo with $n grains"
    case $n in 600) box=(--set box.lx=10 --set box.ly=5);; 1200) box=(--set box.lx=14.142 --set box.ly=7.071);; *) box=();; esac
    "$booming" run teaching-demo --set grains.count=$n "${box[@]}" --set run.steps=1 -o "$out/prep-demo-$n" --force \
      > "$out/prep-demo-$n.log" 2>&1
  fi
done

# --- the points ---------------------------------------------------------------------------------------------
from_osc=(--set start.from=state --set start.file="$out/prep-oscillation/state.h5" --set start.stage=run --set run.time=$record)
from_demo() { echo --set start.from=state --set start.file="$out/prep-demo-$1/state.h5" --set start.stage=run --set run.time=$record; }
echo "running (record $record sqrt(d/g) each)"
for tc in 200 100 50 20 10; do
  run "oscillation-tc$tc" "$root/assets/reproduce/prepare-n8000.toml" "${from_osc[@]}" --set contact.kn=2e5 --set integration.tc_over_dt=$tc
  # shellcheck disable=SC2046
  run "demo-tc$tc" teaching-demo $(from_demo 2400) --set integration.tc_over_dt=$tc
  # shellcheck disable=SC2046
  run "rest-tc$tc" teaching-demo $(from_demo 2400) --set run.theta=0 --set integration.tc_over_dt=$tc
done
for skin in 0.05 0.2 0.4; do
  # shellcheck disable=SC2046
  run "demo-skin$skin" teaching-demo $(from_demo 2400) --set integration.skin=$skin
done
# shellcheck disable=SC2046
run "demo-mu0" teaching-demo $(from_demo 2400) --set contact.mu=0
# shellcheck disable=SC2046
run "demo-n600" teaching-demo --set grains.count=600 --set box.lx=10 --set box.ly=5 $(from_demo 600)
# shellcheck disable=SC2046
run "demo-n1200" teaching-demo --set grains.count=1200 --set box.lx=14.142 --set box.ly=7.071 $(from_demo 1200)
if [ ! -f "$out/demo-audit/analysis.json" ]; then  # the ledger on (every other point has it off)
  # shellcheck disable=SC2046
  "$booming" run teaching-demo $(from_demo 2400) -o "$out/demo-audit" > "$out/demo-audit.log" 2>&1
  "$booming" analyse "$out/demo-audit" > /dev/null 2>&1 || true
fi

"$root/build/bench/restitution_bench" 2e5 0.88 10 20 50 100 200 > "$out/restitution.txt"
/usr/bin/python3 "$root/bench/accuracy_table.py" "$out" "$docs"
"$root/build/bench/accuracy_chart" "$docs/study.csv" "$docs/study.png"
echo "wrote $docs/study.csv, study.md, study.png"
