#!/usr/bin/env bash
# The explorer's window under a virtual X display (Xvfb), driven by real X input (xdotool), as a person
# drives it: a drag over the bed orbits the camera, a drag on the theta slider re-tilts the chute (the
# simulation's applied theta follows), the space key pauses, the s key saves a screenshot; the pixels of a
# screenshot after the orbit differ from one before it, and the window closes cleanly.
set -u
booming=$1
work=$(mktemp -d)
display=:$((90 + RANDOM % 400))
xvfb=""
explorer=""
cleanup() {
  [ -n "$explorer" ] && kill "$explorer" 2>/dev/null
  [ -n "$xvfb" ] && kill "$xvfb" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
fail=0
small=(--set grains.count=600 --set box.lx=10 --set box.ly=5 --set pour.time=5 --set tilt.time=2 --set pour.kn=2e5
       --set ramp.time=0)

Xvfb "$display" -screen 0 1280x800x24 -nolisten tcp > "$work/xvfb.log" 2>&1 &
xvfb=$!
export DISPLAY=$display
for _ in $(seq 50); do xdotool getmouselocation > /dev/null 2>&1 && break; sleep 0.1; done
state=$work/state.json
"$booming" --threads 1 explore teaching-demo "${small[@]}" -o "$work/out" --state-file "$state" --quit-after 120 \
  > "$work/explore.log" 2>&1 &
explorer=$!
for _ in $(seq 600); do [ -f "$state" ] && break; sleep 0.1; done
[ -f "$state" ] || { echo "FAILED: no state file (log: $(cat "$work/explore.log"))"; exit 1; }
window=$(xdotool search --name "booming explore" | head -1)
[ -n "$window" ] || { echo "FAILED: no window named 'booming explore'"; exit 1; }

value() {  # value KEY: a number or word from the state file (flat keys)
  /usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(eval('s'+sys.argv[2]))" "$state" "$1"
}
wait_for() {  # wait_for PYTHON-CONDITION-ON-s
  for _ in $(seq 100); do
    /usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); sys.exit(0 if ($1) else 1)" "$state" 2>/dev/null && return 0
    sleep 0.1
  done
  return 1
}

xdotool mousemove --window "$window" 600 400
xdotool windowfocus --sync "$window" 2>/dev/null
xdotool key s
wait_for "len(s['screenshots']) == 1" || { echo "FAILED: the s key saved no screenshot"; fail=1; }

# A drag over the bed: 100 pixels to the right orbit the camera by 0.4 degrees per pixel.
xdotool mousemove --window "$window" 600 400 mousedown 1
for x in 620 640 660 680 700; do xdotool mousemove --window "$window" $x 400; sleep 0.05; done
sleep 0.2
xdotool mouseup 1
wait_for "abs(s['camera']['orbit'] - 40) < 0.5" || { echo "FAILED: a 100 px drag did not orbit by 40 degrees: $(value "['camera']")"; fail=1; }

# The theta slider, pressed where 30 degrees lies on it.
read -r x y < <(/usr/bin/python3 -c "
import json,sys; s=json.load(open(sys.argv[1])); x0,y0,x1,y1=s['widgets']['theta']['rect']
pad=7; print(int(round(x0+pad+(30/45)*(x1-x0-2*pad))), int(round((y0+y1)/2)))" "$state")
xdotool mousemove --window "$window" "$x" "$y" mousedown 1
sleep 0.3
xdotool mouseup 1
wait_for "abs(s['theta'] - 30) < 0.6 and abs(s['theta_applied'] - s['theta']) < 1e-6" ||
  { echo "FAILED: the theta slider: theta $(value "['theta']"), applied $(value "['theta_applied']")"; fail=1; }

xdotool mousemove --window "$window" 600 400
xdotool windowfocus --sync "$window" 2>/dev/null  # no window manager gives it the focus
xdotool key space
wait_for "s['playing'] == False and s['last_key'] == 'space'" || { echo "FAILED: space did not pause"; fail=1; }
xdotool key s
wait_for "len(s['screenshots']) == 2" || { echo "FAILED: the second screenshot"; fail=1; }

# The screenshots: the bed seen from 40 degrees further round is another picture.
if ! /usr/bin/python3 - "$state" <<'PY'
import json, subprocess, sys
import numpy as np
s = json.load(open(sys.argv[1]))
w, h = s["size"]
def pixels(path):
    raw = subprocess.run(["ffmpeg", "-loglevel", "error", "-i", path, "-f", "rawvideo", "-pix_fmt", "rgb24", "-"],
                         capture_output=True, check=True).stdout
    return np.frombuffer(raw, np.uint8).reshape(h, w, 3).astype(int)
a, b = (pixels(p) for p in s["screenshots"])
view = slice(int(0.4 * w), int(0.65 * w))  # the bed, left of the controls
changed = (np.abs(a[:, view] - b[:, view]).sum(axis=2) > 30).mean()
print(f"view pixels changed by the orbit: {changed:.2f}")
sys.exit(0 if changed > 0.2 else 1)
PY
then
  echo "FAILED: the screenshots before and after the orbit hardly differ"
  fail=1
fi

xdotool windowfocus --sync "$window" 2>/dev/null
xdotool key q
for _ in $(seq 100); do kill -0 "$explorer" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$explorer" 2>/dev/null; then
  echo "FAILED: q did not close the explorer"
  fail=1
else
  wait "$explorer" || { echo "FAILED: the explorer exited with $?: $(tail -3 "$work/explore.log")"; fail=1; }
  explorer=""
fi
[ $fail -eq 0 ] && echo "explore window: orbit, slider, keys, screenshots and quit all work"
exit $fail
