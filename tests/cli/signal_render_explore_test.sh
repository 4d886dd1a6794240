#!/usr/bin/env bash
# Stop signals in the commands that simulate and draw: `booming render SCENE` stopped by SIGINT checkpoints
# its run and closes the video of the frames drawn so far (it decodes, with that many frames), exit 130;
# `booming explore` stopped by SIGTERM while it prepares the bed checkpoints the preparation, which the next
# start continues; stopped by SIGHUP while it runs, it saves the bed and prints the command that starts from
# it, which works (exit 143, 129).
set -euo pipefail
booming=$1
work=$(mktemp -d)
pid=0
trap 'kill -9 $pid 2>/dev/null || true; rm -rf "$work"' EXIT
py=/usr/bin/python3
fail=0
small=(--set grains.count=600 --set box.lx=8 --set box.ly=8 --set pour.time=4 --set tilt.time=2 --set run.time=3)

stopped() {  # stopped PID CODE LOG: waits for PID, checks its exit code
  set +e
  wait "$1"
  local got=$?
  set -e
  if [ "$got" -ne "$2" ]; then echo "FAILED: exit $got (wanted $2): $(tail -c 600 "$3")"; fail=1; return 1; fi
}

# render SCENE: SIGINT in the run stage, once frames were drawn.
"$booming" --threads 1 render teaching-demo "${small[@]}" --set output.frame_interval=0.05 --size 320x180 \
  --run-dir "$work/render" > "$work/render.log" 2>&1 &
pid=$!
# Once the run stage's progress line shows (every 10% of it off a terminal), frames have been drawn.
for _ in $(seq 1 2400); do
  grep -q "^run .*[1-9]0\.0%" "$work/render.log" 2>/dev/null && break
  sleep 0.05
done
kill -INT $pid
if stopped $pid 130 "$work/render.log"; then
  frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$work/render/video.mp4")
  said=$(grep -o 'the video of the [0-9]* frames drawn so far' "$work/render.log" | grep -o '[0-9]*' || true)
  if [ -z "$said" ] || [ "$frames" != "$said" ] || ! grep -q "Continue with: booming run --resume $work/render, then the whole video" "$work/render.log"; then
    echo "FAILED: render: the video has $frames frames, the message says '${said}': $(tail -c 600 "$work/render.log")"; fail=1
  fi
  [ -f "$work/render/video.json" ] || { echo "FAILED: render: no video.json"; fail=1; }
  "$booming" --threads 1 run --resume "$work/render" > "$work/render-resume.log" 2>&1 || { echo "FAILED: render: resume"; fail=1; }
fi

# explore: SIGTERM while the bed is prepared (pour 5, tilt 2), then a start that continues it.
ex=(--threads 1 explore teaching-demo --set grains.count=600 --set box.lx=10 --set box.ly=5 --set pour.time=5 --set tilt.time=2
    --set pour.kn=2e5 --set ramp.time=0 --serve 0 --headless -o "$work/explore" --quit-after 120)
"$booming" "${ex[@]}" > "$work/explore-1.log" 2>&1 &
pid=$!
for _ in $(seq 1 2400); do [ -f "$work/explore/prepared/teaching-demo/state.h5" ] && break; sleep 0.05; done
kill -TERM $pid
if stopped $pid 143 "$work/explore-1.log"; then
  grep -q "the explorer's preparation of the bed" "$work/explore-1.log" || { echo "FAILED: explore: $(tail -c 400 "$work/explore-1.log")"; fail=1; }
  [ -f "$work/explore/prepared/teaching-demo/summary.json" ] && { echo "FAILED: explore: the stopped preparation is marked done"; fail=1; }
  t0=$("$py" -c 'import h5py,sys; print(h5py.File(sys.argv[1],"r")["booming"].attrs["time"])' "$work/explore/prepared/teaching-demo/state.h5")
  # Continued: the preparation ends (summary.json), the bed runs; SIGHUP saves it.
  "$booming" "${ex[@]}" > "$work/explore-2.log" 2>&1 &
  pid=$!
  for _ in $(seq 1 2400); do grep -q "serving" "$work/explore-2.log" && [ -f "$work/explore/prepared/teaching-demo/summary.json" ] && break; sleep 0.05; done
  sleep 2
  kill -HUP $pid
  if stopped $pid 129 "$work/explore-2.log"; then
    tr '\r' '\n' < "$work/explore-2.log" | grep -q "preparing the bed (continued from t = " ||
      { echo "FAILED: explore: the preparation stopped at t = $t0 was not continued: $(tail -c 400 "$work/explore-2.log")"; fail=1; }
    command=$(grep -o 'Continue with: booming explore .*' "$work/explore-2.log" | sed 's/^Continue with: booming //')
    [ -f "$work/explore/stopped/teaching-demo.h5" ] && [ -n "$command" ] || { echo "FAILED: explore: nothing saved: $(tail -c 400 "$work/explore-2.log")"; fail=1; }
    read -r -a again <<<"$command"
    "$booming" --threads 1 "${again[@]}" --serve 0 --headless --quit-after 3 > "$work/explore-3.log" 2>&1 ||
      { echo "FAILED: explore: the printed command fails: $command: $(tail -c 400 "$work/explore-3.log")"; fail=1; }
  fi
fi
exit $fail
