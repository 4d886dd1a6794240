#!/usr/bin/env bash
# The explorer's interface frame rate: a window (under Xvfb when there is no display) at 960x540 showing
# the paper's bed of 8000 grains (the shipped steady state at kn = 2e4, theta = 20, flowing) while the
# simulation runs, for SECONDS (default 75: the last 60 s are measured). Prints the mean frame rate and the
# 5th percentile over the last 60 s (goal: >= 20 frames/s), and the simulation's rate meanwhile.
# Nothing else should run meanwhile (two cores: the simulation has one, the drawing the other).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
booming=${BOOMING:-$root/build/booming}
seconds=${1:-75}
work=$(mktemp -d)
xvfb=""
trap '[ -n "$xvfb" ] && kill "$xvfb" 2>/dev/null; rm -rf "$work"' EXIT
if [ -z "${DISPLAY:-}" ]; then
  export DISPLAY=:$((500 + RANDOM % 400))
  Xvfb "$DISPLAY" -screen 0 1280x800x24 -nolisten tcp > /dev/null 2>&1 &
  xvfb=$!
  sleep 1
fi
"$booming" explore "$root/assets/reproduce/prepare-n8000.toml" --set start.from=state --set start.file="$root/assets/reproduce/n8000.h5" \
  --size 960x540 -o "$work/out" --state-file "$work/state.json" --quit-after "$seconds" 2>&1 | grep -v "^explore: preparing\|^explore: starting" || true
/usr/bin/python3 - "$work/state.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"explore fps (960x540, 8000 grains, simulation running): mean {s['fps']:.1f}, "
      f"5th percentile over 60 s {s['fps_p5_60s']:.1f} (goal >= 20); simulation {s['simulated_per_second']:.3f} "
      f"sqrt(d/g) per second at dt = {s['dt']:.3g}")
PY
