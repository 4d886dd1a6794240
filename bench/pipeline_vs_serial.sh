#!/usr/bin/env bash
# A video of a scene two ways, in one run on this machine: `booming run` then `booming render DIR` (one
# after the other), against `booming render SCENE` (simulation, drawing and encoding overlapped). The
# teaching demo with a measured run of RUN_TIME sqrt(d/g) (default 10), 1280x720 with the panel. Prints
# the wall time of the run stage, of the render and of the whole job. Run it alone.
#   bench/pipeline_vs_serial.sh [RUN_TIME]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
runtime=${1:-10}
"$root/scripts/setup"
"$root/scripts/build" > /dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
booming="$root/build/booming"
now() { date +%s.%N; }
stage() { tr '\r' '\n' < "$1" | sed -n "s/^$2 .*done in \([0-9.]*\) s.*/\1/p" | tail -1; }
t0=$(now)
"$booming" run teaching-demo --set run.time="$runtime" -o "$work/serial" > "$work/run.log" 2>&1
t1=$(now)
"$booming" render "$work/serial" > "$work/render.log" 2>&1
t2=$(now)
"$booming" render teaching-demo --set run.time="$runtime" --run-dir "$work/live" > "$work/live.log" 2>&1
t3=$(now)
python3 - "$t0" "$t1" "$t2" "$t3" "$(stage "$work/run.log" run)" "$(stage "$work/live.log" run)" <<'PY'
import sys
t0, t1, t2, t3, serial_run, live_run = map(float, sys.argv[1:])
print(f"serial:   run job {t1 - t0:6.1f} s (run stage {serial_run:.1f} s) + render {t2 - t1:6.1f} s = {t2 - t0:6.1f} s")
print(f"pipeline: whole job {t3 - t2:6.1f} s (run stage with drawing and encoding {live_run:.1f} s)")
print(f"run stage + its video: serial {serial_run + (t2 - t1):.1f} s, pipeline {live_run:.1f} s "
      f"({(serial_run + (t2 - t1)) / live_run:.2f}x)")
PY
grep pipeline: "$work/live.log"
