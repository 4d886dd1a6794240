#!/usr/bin/env bash
# The main job's scene does what it is for: in its record the bed's mean vertical velocity has a spectral
# peak at least 10 times its background, and the vertical velocities of a layer near the bottom and a layer
# near the top are coherent (>= 0.8) at that frequency.
set -euo pipefail
booming=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$booming" run teaching-demo -o "$work/demo" > "$work/run.log" 2>&1 || { cat "$work/run.log"; exit 1; }
"$booming" analyse "$work/demo"
/usr/bin/python3 - "$work/demo/analysis.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1]))
ok = a["peak_ratio"] >= 10 and a["coherence_bottom_top"] >= 0.8
print(f"teaching-demo: peak {a['peak_ratio']:.1f} x background (>= 10), coherence {a['coherence_bottom_top']:.3f} "
      f"(>= 0.8) at f = {a['peak_frequency']:.3f} sqrt(g/d): " + ("ok" if ok else "FAILED"))
sys.exit(0 if ok else 1)
PY
