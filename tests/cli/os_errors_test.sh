#!/usr/bin/env bash
# The operating system's refusals end a run with exit code 4 and a message naming the path, the system's
# reason and what to do, the files written so far left readable: a disk that fills up (a 3 MB tmpfs; the
# run then moved to a disk with room resumes to the end, bit for bit as an uninterrupted run), a read-only
# folder (for a run and for an analysis), and an output folder removed while the run writes into it.
# The tmpfs parts need root (mount); without it they are skipped and say so.
set -uo pipefail
booming=$1
work=$(mktemp -d)
pid=0
mounts=()
cleanup() {
  kill -9 $pid 2>/dev/null || true
  for m in "${mounts[@]}"; do umount "$m" 2>/dev/null || true; done
  chmod -R u+w "$work" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
py=/usr/bin/python3
fail=0
small=(--set grains.count=600 --set box.lx=8 --set box.ly=8 --set pour.time=4 --set tilt.time=2
       --set run.time=6 --set output.checkpoint_interval=1 --set output.frame_interval=0.5 --set scene.name=os)

expect4() {  # expect4 LOG WORDS...: exit code 4 and each of WORDS in the log
  local log=$1 code=$2
  shift 2
  if [ "$code" -ne 4 ]; then echo "FAILED: exit $code (wanted 4): $(tail -c 700 "$log")"; fail=1; return 1; fi
  for w in "$@"; do
    grep -qF -- "$w" "$log" || { echo "FAILED: no '$w' in: $(tail -c 700 "$log")"; fail=1; return 1; }
  done
}

tmpfs() {  # tmpfs DIR SIZE [ro]: mounts a tmpfs there, or returns 1
  mkdir -p "$1"
  mount -t tmpfs -o "size=$2${3:+,$3}" tmpfs "$1" 2>/dev/null || return 1
  mounts+=("$1")
}

# A full disk.
if tmpfs "$work/full" 3m; then
  "$booming" --threads 1 run teaching-demo "${small[@]}" -o "$work/whole" > "$work/whole.log" 2>&1 || { echo "FAILED: reference run"; exit 1; }
  "$booming" --threads 1 run teaching-demo "${small[@]}" -o "$work/full/run" > "$work/full.log" 2>&1
  if expect4 "$work/full.log" $? "No space left on device" "the disk mounted at $work/full" "$work/full/run" \
       "continue with: booming run --resume $work/full/run"; then
    for f in state.h5 series.h5; do
      h5dump -H "$work/full/run/$f" > /dev/null 2> "$work/h5dump.err" ||
        { echo "FAILED: the full disk left $f unreadable: $(head -c 400 "$work/h5dump.err"); the folder: $(ls -la "$work/full/run" | tr '\n' ';'); the run said: $(tail -c 500 "$work/full.log")"; fail=1; }
    done
    ls "$work/full/run" | grep -q '\.tmp' && { echo "FAILED: a temporary file was left on the full disk: $(ls "$work/full/run")"; fail=1; }
    cp -a "$work/full/run" "$work/moved"
    if "$booming" --threads 1 run --resume "$work/moved" > "$work/moved.log" 2>&1; then
      "$py" - "$work/whole" "$work/moved" <<'PY' || fail=1
import h5py, numpy as np, sys
a, b = sys.argv[1:]
n = 0
for name in ["state.h5", "series.h5", "trajectory.h5"]:
    with h5py.File(f"{a}/{name}", "r") as fa, h5py.File(f"{b}/{name}", "r") as fb:
        def visit(path, obj):
            global n
            if isinstance(obj, h5py.Dataset):
                x, y = obj[()], fb[path][()]
                if x.shape != y.shape or not np.array_equal(x, y):
                    sys.exit(f"FAILED: {name}:/{path} of the run resumed after the full disk differs")
                n += 1
        fa.visititems(visit)
print(f"full disk: stopped with exit code 4; moved and resumed, identical to the uninterrupted run ({n} datasets)")
PY
    else
      echo "FAILED: the run moved off the full disk does not resume: $(tail -c 600 "$work/moved.log")"; fail=1
    fi
  fi
else
  echo "SKIPPED: the full disk (mounting a tmpfs needs root)"
fi

# A read-only folder: a run refused before its first step; an analysis of a finished run on a disk made read-only.
if tmpfs "$work/ro" 1m ro; then
  "$booming" --threads 1 run teaching-demo "${small[@]}" -o "$work/ro/run" > "$work/ro.log" 2>&1
  expect4 "$work/ro.log" $? "Read-only file system" "$work/ro" "mounted read-only"
  if tmpfs "$work/done" 20m; then
    "$booming" --threads 1 run teaching-demo "${small[@]}" --set output.frame_interval=0 -o "$work/done/run" > /dev/null 2>&1
    mount -o remount,ro "$work/done"
    "$booming" analyse "$work/done/run" > "$work/analyse.log" 2>&1
    expect4 "$work/analyse.log" $? "Read-only file system" "$work/done/run/analysis.json"
  fi
else
  mkdir -p "$work/ro"
  chmod a-w "$work/ro"
  if [ "$(id -u)" -ne 0 ]; then
    "$booming" --threads 1 run teaching-demo "${small[@]}" -o "$work/ro/run" > "$work/ro.log" 2>&1
    expect4 "$work/ro.log" $? "Permission denied" "$work/ro"
  else
    echo "SKIPPED: the read-only folder (root writes anywhere, and cannot mount here)"
  fi
fi

# The output folder removed while the run writes into it (in its run stage): named within seconds.
# (run.time 60: the run cannot end before the folder goes, however slow the machine's polling of its series is)
"$booming" --threads 1 run teaching-demo "${small[@]}" --set run.time=60 -o "$work/gone" > "$work/gone.log" 2>&1 &
pid=$!
for _ in $(seq 1 2400); do
  if "$py" - "$work/gone/series.h5" <<'PY' 2>/dev/null; then break; fi
import h5py, sys
with h5py.File(sys.argv[1], "r", swmr=True) as f:
    sys.exit(0 if f["observables/vz_bed/value"].shape[0] >= 300 else 1)
PY
  sleep 0.05
done
rm -rf "$work/gone"
removed=$(date +%s.%N)
wait $pid
code=$?
took=$(echo "$(date +%s.%N) - $removed" | bc)
expect4 "$work/gone.log" $code "the output folder $work/gone was removed while the run wrote into it" "run the scene again" &&
  echo "removed folder: exit code 4, $took s after the removal"
exit $fail
