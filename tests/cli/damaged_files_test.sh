#!/usr/bin/env bash
# Damaged files are refused within a second or two, with exit code 2 and a message naming the file, what is
# wrong and what to do, and are left as they are: a stopped run whose state.h5 was overwritten resumes from
# state.prev.h5 (saying so, the damaged one moved aside); both damaged, it names both; a truncated state.h5
# and a series.h5 with 2 MB overwritten stop `booming analyse`; a damaged prepared state names how to restore
# it; a damaged trajectory.h5 stops `booming render`. Prints how long each refusal took.
set -uo pipefail
booming=$1
work=$(mktemp -d)
pid=0
trap 'kill -9 $pid 2>/dev/null || true; rm -rf "$work"' EXIT
py=/usr/bin/python3
fail=0
small=(--set grains.count=600 --set box.lx=8 --set box.ly=8 --set pour.time=4 --set tilt.time=2
       --set run.time=6 --set output.checkpoint_interval=1 --set output.frame_interval=0.5 --set scene.name=damaged)

overwrite() {  # overwrite FILE OFFSET BYTES: random bytes in place
  head -c "$3" /dev/urandom | dd of="$1" bs=1 seek="$2" conv=notrunc status=none
}

refused() {  # refused LOG WORDS -- command...: exit code 2 within 2 s, the words in its message
  local log=$1 words=$2
  shift 3
  local start end code
  start=$(date +%s.%N)
  timeout 60 "$@" > "$log" 2>&1
  code=$?
  end=$(date +%s.%N)
  local took
  took=$(echo "$end - $start" | bc)
  if [ "$code" -ne 2 ] || ! grep -qF -- "$words" "$log" || [ "$(echo "$took > 2" | bc)" -eq 1 ]; then
    echo "FAILED: $* -> exit $code in $took s (wanted 2 within 2 s, with '$words'): $(tail -c 600 "$log")"; fail=1; return 1
  fi
  printf 'refused in %.3f s: %s\n' "$took" "$(grep -o 'error: .*' "$log" | cut -c1-160)"
}

# A run stopped in its run stage (state.h5 with the neighbour list, state.prev.h5 the periodic checkpoint).
run="$work/run"
"$booming" --threads 1 run teaching-demo "${small[@]}" -o "$run" > "$work/run.log" 2>&1 &
pid=$!
for _ in $(seq 1 2400); do
  if "$py" - "$run/series.h5" <<'PY' 2>/dev/null; then break; fi
import h5py, sys
with h5py.File(sys.argv[1], "r", swmr=True) as f:
    sys.exit(0 if f["observables/vz_bed/value"].shape[0] >= 1200 else 1)
PY
  sleep 0.05
done
kill -TERM $pid
wait $pid
[ -f "$run/state.prev.h5" ] || { echo "FAILED: no state.prev.h5 beside state.h5: $(ls "$run")"; exit 1; }

# Both checkpoints damaged: nothing to resume from, both named.
cp -a "$run" "$work/both"
overwrite "$work/both/state.h5" 2048 100000
truncate -s 50000 "$work/both/state.prev.h5"
refused "$work/both.log" "so is $work/both/state.prev.h5 (it is truncated" -- "$booming" run --resume "$work/both"

# The last checkpoint damaged: the resume takes the one before it and says so.
overwrite "$run/state.h5" 2048 100000
if "$booming" --threads 1 run --resume "$run" > "$work/resume.log" 2>&1; then
  grep -q "warning: $run/state.h5 is damaged" "$work/resume.log" && grep -q "moved to $run/state.damaged.h5" "$work/resume.log" &&
    grep -q "resuming from $run/state.prev.h5 (the checkpoint before it)" "$work/resume.log" ||
    { echo "FAILED: the resume does not say it took state.prev.h5: $(head -c 600 "$work/resume.log")"; fail=1; }
  [ -f "$run/state.damaged.h5" ] && [ -f "$run/summary.json" ] || { echo "FAILED: after the resume: $(ls "$run")"; fail=1; }
  echo "resumed from state.prev.h5: $(grep -o 'resuming from .*' "$work/resume.log")"
else
  echo "FAILED: the resume from state.prev.h5: $(tail -c 600 "$work/resume.log")"; fail=1
fi

# The finished run's files damaged, one at a time.
cp -a "$run" "$work/truncated"
truncate -s $(( $(stat -c %s "$work/truncated/state.h5") / 2 )) "$work/truncated/state.h5"
refused "$work/truncated.log" "$work/truncated/state.h5 is damaged: it is truncated" -- "$booming" analyse "$work/truncated"
cp -a "$run" "$work/series"
overwrite "$work/series/series.h5" 1000000 2000000
refused "$work/series.log" "$work/series/series.h5 is damaged" -- "$booming" analyse "$work/series"
[ -e "$work/series/analysis.json" ] && { echo "FAILED: an analysis was written from a damaged series"; fail=1; }
cmp -s "$work/series/state.h5" "$run/state.h5" || { echo "FAILED: a refused analysis touched state.h5"; fail=1; }

# A prepared state of the study, damaged.
mkdir -p "$work/assets/reproduce"
cp "$(dirname "$0")/../../assets/reproduce/hertz-n-500.h5" "$work/assets/reproduce/"
overwrite "$work/assets/reproduce/hertz-n-500.h5" 40000 20000
refused "$work/prepared.log" "scripts/prepare-reproduce hertz-n-500" -- \
  "$booming" export "$work/assets/reproduce/hertz-n-500.h5" --format extxyz -o "$work/x.extxyz"

# A damaged trajectory, for the renderer.
if "$booming" render --help > /dev/null 2>&1; then
  cp -a "$run" "$work/frames"
  overwrite "$work/frames/trajectory.h5" 2048 8192
  refused "$work/frames.log" "$work/frames/trajectory.h5 is damaged" -- "$booming" render "$work/frames" --size 320x180
  [ -e "$work/frames/video.mp4" ] && { echo "FAILED: a video was written from a damaged trajectory"; fail=1; }
fi
exit $fail
