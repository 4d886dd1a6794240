#!/usr/bin/env bash
# A run killed with SIGKILL after a checkpoint, then resumed, ends with results identical to an
# uninterrupted run (same thread count): state.h5, series.h5 and trajectory.h5 compared dataset by dataset
# with h5py (a reader that is not ours); the killed run's series.h5 reads up to its last flush; h5dump
# reads every file.
set -euo pipefail
booming=$1
work=$(mktemp -d)
trap 'kill -9 $pid 2>/dev/null || true; rm -rf "$work"' EXIT
pid=0
py=/usr/bin/python3  # Debian's python3-h5py
small=(--set grains.count=600 --set box.lx=8 --set box.ly=8 --set pour.time=4 --set tilt.time=2
       --set run.time=6 --set output.checkpoint_interval=1 --set output.frame_interval=0.5 --set scene.name=resume)

"$booming" --threads 2 run teaching-demo "${small[@]}" -o "$work/a" > "$work/a.log" 2>&1

"$booming" --threads 2 run teaching-demo "${small[@]}" -o "$work/b" > "$work/b.log" 2>&1 &
pid=$!
# Wait for a checkpoint inside the measured run (series rows written), then kill without warning.
for _ in $(seq 1 600); do
  if [ -f "$work/b/state.h5" ] && "$py" - "$work/b/state.h5" <<'PY' 2>/dev/null; then break; fi
import h5py, sys
with h5py.File(sys.argv[1], "r") as f:
    sys.exit(0 if f["booming/numbers"].attrs["series_rows"] > 200 else 1)
PY
  sleep 0.05
done
kill -9 $pid
wait $pid 2>/dev/null || true
if [ -f "$work/b/summary.json" ]; then
  echo "FAILED: the run finished before it could be killed (make the run longer)"; exit 1
fi
"$py" - "$work/b" <<'PY'
import h5py, sys
d = sys.argv[1]
with h5py.File(d + "/state.h5", "r") as s, h5py.File(d + "/series.h5", "r", swmr=True) as f:
    rows = int(s["booming/numbers"].attrs["series_rows"])
    have = f["observables/vz_bed/value"].shape[0]
    print(f"killed run: checkpoint at step {s['booming'].attrs['step']} counts {rows} samples; its series.h5 reads {have}")
    assert have >= rows, "series.h5 lost samples the checkpoint counts"
PY
"$booming" --threads 2 run --resume "$work/b" > "$work/b-resume.log" 2>&1

"$py" - "$work/a" "$work/b" <<'PY'
import h5py, numpy as np, sys
a, b = sys.argv[1:]
compared = 0
for name in ["state.h5", "series.h5", "trajectory.h5"]:
    with h5py.File(f"{a}/{name}", "r") as fa, h5py.File(f"{b}/{name}", "r") as fb:
        def visit(path, obj):
            global compared
            if isinstance(obj, h5py.Dataset):
                x, y = obj[()], fb[path][()]
                if x.shape != y.shape or not np.array_equal(x, y):
                    sys.exit(f"FAILED: {name}:/{path} differs between the uninterrupted and the resumed run")
                compared += 1
        fa.visititems(visit)
print(f"resumed run identical to the uninterrupted one: {compared} datasets, bit for bit")
PY
for f in state.h5 series.h5 trajectory.h5; do
  h5dump -H "$work/b/$f" > /dev/null || { echo "FAILED: h5dump cannot read $f"; exit 1; }
done
grep -q 'Xdmf' "$work/b/trajectory.xdmf"
echo "h5dump reads state.h5, series.h5 and trajectory.h5"
