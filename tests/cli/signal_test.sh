#!/usr/bin/env bash
# SIGTERM, SIGINT and SIGHUP stop a run at the next chunk boundary: it writes a checkpoint (with the engine's
# neighbour list, between two periodic checkpoints), closes series.h5 and trajectory.h5, says what it saved
# and how to resume, and exits 143, 130, 129; resumed, it ends bit for bit where an uninterrupted run ends
# (state.h5, series.h5 and trajectory.h5 compared dataset by dataset with h5py). A second signal ends the
# process at once, leaving its files readable (and resumable) as a kill does.
set -euo pipefail
booming=$1
work=$(mktemp -d)
pid=0
trap 'kill -9 $pid 2>/dev/null || true; rm -rf "$work"' EXIT
py=/usr/bin/python3  # Debian's python3-h5py
small=(--set grains.count=600 --set box.lx=8 --set box.ly=8 --set pour.time=4 --set tilt.time=2
       --set run.time=6 --set output.checkpoint_interval=4 --set output.frame_interval=0.5 --set scene.name=signal)
fail=0

"$booming" --threads 1 run teaching-demo "${small[@]}" -o "$work/whole" > "$work/whole.log" 2>&1

# Waits until the run writing into $1 is in stage $2 and, in the run stage, has written $3 series rows.
wait_for() {
  for _ in $(seq 1 2400); do
    if "$py" - "$1" "$2" "$3" <<'PY' 2>/dev/null; then return 0; fi
import h5py, sys
d, stage, rows = sys.argv[1], sys.argv[2], int(sys.argv[3])
if stage != "run":
    with h5py.File(d + "/state.h5", "r") as f:
        sys.exit(0 if f["booming/strings"].attrs["stage"].decode() == stage else 1)
with h5py.File(d + "/series.h5", "r", swmr=True) as f:
    sys.exit(0 if f["observables/vz_bed/value"].shape[0] >= rows else 1)
PY
    sleep 0.05
  done
  echo "FAILED: $1 never reached the $2 stage ($3 rows)"; exit 1
}

compare() {
  "$py" - "$1" "$2" <<'PY'
import h5py, numpy as np, sys
a, b = sys.argv[1:]
compared = 0
for name in ["state.h5", "series.h5", "trajectory.h5"]:
    with h5py.File(f"{a}/{name}", "r") as fa, h5py.File(f"{b}/{name}", "r") as fb:
        def visit(path, obj):
            global compared
            if isinstance(obj, h5py.Dataset):
                x, y = obj[()], fb[path][()]
                if x.shape != y.shape or not np.array_equal(x, y, equal_nan=x.dtype.kind == "f"):
                    sys.exit(f"FAILED: {b}/{name}:/{path} differs from the uninterrupted run's")
                compared += 1
        fa.visititems(visit)
print(f"{b}: resumed run identical to the uninterrupted one, {compared} datasets bit for bit")
PY
}

# signal, expected exit code, stage to wait for, series rows to wait for
for spec in "TERM 143 run 700" "INT 130 run 1900" "HUP 129 ramp 0"; do
  read -r sig code stage rows <<<"$spec"
  dir="$work/$sig"
  "$booming" --threads 1 run teaching-demo "${small[@]}" -o "$dir" > "$dir.log" 2>&1 &
  pid=$!
  wait_for "$dir" "$stage" "$rows"
  kill -"$sig" $pid
  set +e
  wait $pid
  got=$?
  set -e
  if [ "$got" -ne "$code" ] || ! grep -q "SIG$sig: stopped at t = " "$dir.log" ||
     ! grep -q "Continue with: booming run --resume $dir" "$dir.log"; then
    echo "FAILED: SIG$sig: exit $got (wanted $code), output: $(tail -c 600 "$dir.log")"; fail=1; continue
  fi
  [ -e "$dir/summary.json" ] && { echo "FAILED: SIG$sig: the stopped run wrote summary.json"; fail=1; }
  for f in state.h5 state.prev.h5 series.h5 trajectory.h5; do
    [ "$stage" != run ] && [ "$f" != state.h5 ] && [ "$f" != state.prev.h5 ] && continue
    h5dump -H "$dir/$f" > /dev/null || { echo "FAILED: SIG$sig: h5dump cannot read the stopped run's $f"; fail=1; }
  done
  "$py" - "$dir" <<'PY' || fail=1
import h5py, sys
with h5py.File(sys.argv[1] + "/state.h5", "r") as s:
    stage = s["booming/strings"].attrs["stage"].decode()
    listed = "booming/neighbour_list" in s
    print(f"{sys.argv[1]}: stopped in the {stage} stage at t = {s['booming'].attrs['time']:.4f}, "
          f"{'with' if listed else 'without'} the neighbour list")
PY
  "$booming" --threads 1 run --resume "$dir" > "$dir-resume.log" 2>&1 ||
    { echo "FAILED: SIG$sig: the resume failed: $(tail -c 600 "$dir-resume.log")"; fail=1; continue; }
  grep -q "resuming from $dir/state.h5" "$dir-resume.log" || { echo "FAILED: SIG$sig: the resume does not say where from"; fail=1; }
  compare "$work/whole" "$dir" || fail=1
done

# Two signals: the second ends the process at once, by that signal. (Two of the same kind sent at once may
# merge into one, as the kernel queues one pending standard signal of each kind: TERM, then INT.)
dir="$work/twice"
"$booming" --threads 1 run teaching-demo "${small[@]}" -o "$dir" > "$dir.log" 2>&1 &
pid=$!
wait_for "$dir" run 300
kill -TERM $pid
kill -INT $pid
set +e
wait $pid
got=$?
set -e
# Both may be pending when the process next runs; the kernel then delivers them in the order of their numbers
# (INT before TERM), so the second is either: the exit is by that one, 130 or 143.
if [ "$got" -ne 130 ] && [ "$got" -ne 143 ]; then echo "FAILED: SIGTERM then SIGINT: exit $got (wanted 130 or 143, by the second)"; fail=1; fi
grep -q "a second signal: stopping at once" "$dir.log" || { echo "FAILED: two signals: $(tail -c 400 "$dir.log")"; fail=1; }
# As after a kill: series.h5 reads up to its last flush (as a SWMR reader), and the run resumes from state.h5.
"$py" -c 'import h5py, sys; h5py.File(sys.argv[1], "r", swmr=True)["observables/vz_bed/value"][()]' "$dir/series.h5" ||
  { echo "FAILED: two signals left series.h5 unreadable"; fail=1; }
"$booming" --threads 1 run --resume "$dir" > "$dir-resume.log" 2>&1 || { echo "FAILED: two signals: no resume"; fail=1; }
compare "$work/whole" "$dir" || fail=1
exit $fail
