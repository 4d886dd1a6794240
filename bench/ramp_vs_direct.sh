#!/usr/bin/env bash
# Does preparing with a softer kn and ramping it change the physics? Runs teaching-demo twice: as shipped
# (pour and tilt at kn = 2e4, geometric ramp to 2e5 over 10 sqrt(d/g)) and prepared at the target kn
# throughout (pour.kn = 2e5; the ramp stage then only holds the final angle), analyses both over the same
# window (8 sqrt(d/g) from 2 sqrt(d/g) after the flow stopped: the ringing bed's frequency still rises while
# it compacts, so windows must match), and prints the lowest-mode frequencies, the preparation's cost, and
# whether the frequencies agree within the window's resolution 1/8 sqrt(g/d).
#   bench/ramp_vs_direct.sh [OUTDIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/recordings/bench-ramp}
booming="$root/build/booming"
"$booming" run teaching-demo -o "$out/ramped" --force > "$out.ramped.log" 2>&1
"$booming" run teaching-demo --set pour.kn=2e5 -o "$out/direct" --force > "$out.direct.log" 2>&1
for r in ramped direct; do "$booming" analyse "$out/$r" --force --after-stop 2 --length 8 > /dev/null; done
/usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
res = {}
for r in ["ramped", "direct"]:
    a = json.load(open(f"{out}/{r}/analysis.json"))
    s = json.load(open(f"{out}/{r}/summary.json"))
    prep = sum(st["wall_seconds"] for st in s["stages"] if st["name"] != "run")
    res[r] = a
    print(f"{r:7s} f = {a['refined_frequency']:.4f} sqrt(g/d) (stopped at t = {a['stop_time']:.2f})  peak {a['peak_ratio']:.0f} x background  coherence "
          f"{a['coherence_bottom_top']:.3f}  preparation {prep:.1f} s wall, whole run {s['wall_seconds']:.1f} s")
d = abs(res["ramped"]["refined_frequency"] - res["direct"]["refined_frequency"])
tol = 1.0 / 8.0
print(f"difference {d:.4f} sqrt(g/d) ({100 * d / res['direct']['refined_frequency']:.2f}%), window resolution {tol}: " +
      ("same frequency within the resolution" if d <= tol else "DIFFERENT"))
PY
