#!/usr/bin/env bash
# booming reproduce --smoke: the study's machinery end to end on beds of a few hundred grains that it
# prepares itself (its numbers are not the paper's, and the test asserts none of them): every statement of
# report.json has a rule and one of the four verdicts, the repose searches found brackets and ran their second
# seed, flows were equilibrated, settled and recorded, the report's run table has a row per point, and a rerun
# starts no segment (everything is derived again from the folders).
set -euo pipefail
booming=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$booming" reproduce --smoke -o "$work/r" > "$work/log" 2>&1 || { tail -30 "$work/log"; exit 1; }
/usr/bin/python3 - "$work/r" <<'PY'
import json, os, sys
root = sys.argv[1]
report = json.load(open(os.path.join(root, "report.json")))
ids = [s["id"] for s in report["statements"]]
expected = ["repose", "oscillation", "amplitude_kn", "f_kn", "f_over_chain", "f_depth", "rest", "sigma", "dunes"]
ok = sorted(ids) == sorted(expected)
ok = ok and all(s["verdict"] in ("agrees", "disagrees", "not detected", "not run") and s["rule"]
                for s in report["statements"] + report["beyond"])
ok = ok and sorted(s["id"] for s in report["beyond"]) == ["hertz_depth", "hertz_glass", "soft_layer"]
runs = report["runs"]
kinds = {k: sum(1 for r in runs if r["kind"] == k) for k in ("prepare", "repose", "flow", "rest")}
ok = ok and report["points_done"] == report["points_known"] == len(runs)
ok = ok and kinds["prepare"] == 5 and kinds["rest"] == 4 and kinds["flow"] >= 3 and kinds["repose"] >= 6
ok = ok and any(r["seed"] == 2 for r in runs)
# The stiffest flow's second ensemble member runs, and the oscillation statement shows it beside its rule's flows.
seed2 = [r["point"] for r in runs if r["kind"] == "flow" and r["seed"] == 2]
oscillation = next(s for s in report["statements"] if s["id"] == "oscillation")
ok = ok and len(seed2) == 1 and seed2[0] in oscillation["points"] and "second seed (beside the rule)" in oscillation["measured"]
# And the flow at the paper's own angle.
paper = [r["point"] for r in runs if r["kind"] == "flow" and r["point"].endswith("/theta20.00")]
ok = ok and len(paper) == 1 and paper[0] in oscillation["points"] and "the paper's angle 20 (beside the rule)" in oscillation["measured"]
# Every flow that did not stop has its record analysed.
ok = ok and all("f_v" in r for r in runs if r["kind"] == "flow" and r["state"] != "stops")
md = open(os.path.join(root, "report.md")).read()
rows = [l for l in md.splitlines() if l.startswith("| ") and l.split("|")[1].strip().split("/")[0] in ("prepare", "repose", "flow", "rest")]
ok = ok and len(rows) == len(runs)
print(f"reproduce --smoke: {len(ids)} statements ({', '.join(s['verdict'] for s in report['statements'])}), "
      f"{len(runs)} points {kinds}: " + ("ok" if ok else "FAILED"))
sys.exit(0 if ok else 1)
PY
"$booming" reproduce --smoke -o "$work/r" > "$work/again" 2>&1
if grep -q "started" "$work/again"; then cat "$work/again"; echo "FAILED: the rerun started segments again"; exit 1; fi
echo "rerun: no segment started"
# Its settled flows at the stiffest kn shipped (--ship), then recorded by the quick plan from those states alone: each
# quick record is the study's own record again (the same state, length and rules: the engine is deterministic), and
# the quick report says which statements a quick run cannot settle.
"$booming" reproduce --smoke -o "$work/r" --ship "$work/steady" > "$work/ship.log"
"$booming" reproduce --quick --steady-states "$work/steady" -o "$work/q" > "$work/quick.log" 2>&1 || { tail -30 "$work/quick.log"; exit 1; }
/usr/bin/python3 - "$work/r/report.json" "$work/q/report.json" "$work/steady/steady.json" <<'PY'
import json, sys
full, quick, steady = (json.load(open(p)) for p in sys.argv[1:4])
fv = {r["point"]: r.get("f_v") for r in full["runs"]}
shipped = [s["point"] for s in steady["states"]]
ok = len(shipped) >= 1 and quick["plan"] == "quick" and sorted(r["point"] for r in quick["runs"]) == sorted(shipped)
ok = ok and all(r.get("f_v") is not None and r["f_v"] == fv[r["point"]] for r in quick["runs"])
verdicts = {s["id"]: s for s in quick["statements"]}
ok = ok and all(verdicts[i]["verdict"] == "not run" and verdicts[i]["measured"].startswith("a quick run cannot settle this")
                for i in ("repose", "f_kn", "amplitude_kn", "f_depth", "rest", "sigma"))
print(f"quick from {len(shipped)} shipped state(s): " + ("the study's records again, the unsettled claims named" if ok else "FAILED"))
sys.exit(0 if ok else 1)
PY
grep -q "What a quick run cannot settle" "$work/q/report.md" || { echo "FAILED: the quick report does not say what it cannot settle"; exit 1; }
# A quick run never writes into the full study's folder (their points share names).
if "$booming" reproduce --quick --steady-states "$work/steady" -o "$work/r" > "$work/clash.log" 2>&1; then
  echo "FAILED: the quick plan ran in the smoke study's folder"; exit 1
fi
grep -q "holds the smoke study" "$work/clash.log" || { cat "$work/clash.log"; exit 1; }
# Carried to another machine (scripts/study save, then its folder brought back): what was kept is all the study
# needs, so the study there starts no segment and reports the same points.
mkdir -p "$work/s"
ln -s "$work/r" "$work/s/reproduce"
STUDY="$work/s" STUDY_ARCHIVE="$work/archive" "$(dirname "$0")/../../scripts/study" save > "$work/save.log"
mkdir -p "$work/restored"
cp -r "$work/archive/." "$work/restored/"
"$booming" reproduce --smoke -o "$work/restored" > "$work/restored.log" 2>&1
if grep -q "started" "$work/restored.log"; then cat "$work/restored.log"; echo "FAILED: the study brought back started segments again"; exit 1; fi
/usr/bin/python3 - "$work/r/report.json" "$work/restored/report.json" <<'PY'
import json, os, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
key = lambda r: (r["point"], r.get("f_v"), r["state"])
ok = sorted(map(key, a["runs"])) == sorted(map(key, b["runs"]))
# The figures are drawn again from what was kept (the records' series are not kept), each shown in the report.
root = os.path.dirname(sys.argv[2])
md = open(os.path.join(root, "report.md")).read()
ok = ok and a["figures"] == b["figures"] and "repose.png" in b["figures"]
ok = ok and all(os.path.getsize(os.path.join(root, f)) > 0 and f"]({f})" in md for f in b["figures"])
print(f"saved and brought back: {len(b['runs'])} points, {len(b['figures'])} figures, " + ("the same study" if ok else "FAILED: another study"))
sys.exit(0 if ok else 1)
PY
# The same study under mpirun (rank 0 schedules, ranks 1 and 2 run the segments): the same points, the same
# measurements (the engine is bit-identical whatever runs it), the same verdicts.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
mpirun -n 3 "$booming" reproduce --smoke -o "$work/mpi" > "$work/mpi.log" 2>&1 || { tail -30 "$work/mpi.log"; exit 1; }
/usr/bin/python3 - "$work/r/report.json" "$work/mpi/report.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
key = lambda r: (r["point"], r.get("f_v"), r["state"])
ok = sorted(map(key, a["runs"])) == sorted(map(key, b["runs"])) and \
     [s["verdict"] for s in a["statements"]] == [s["verdict"] for s in b["statements"]]
print(f"mpirun -n 3: {len(b['runs'])} points, " + ("the same measurements and verdicts" if ok else "FAILED: another study"))
sys.exit(0 if ok else 1)
PY
