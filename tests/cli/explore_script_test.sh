#!/usr/bin/env bash
# A scripted explorer session, headless: timed actions through the same input and control paths as a
# person's (a mouse drag over the bed, the theta slider dragged, a key, a caption, a screenshot) make a video
# with sound whose frames show each change: identical frames while nothing changes (the bed paused), the
# orbit turning the picture, the slider's theta reaching the simulation. Bad scripts fail with the key named.
set -u
booming=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
cat > "$work/demo.toml" <<TOML
[demo]
scene = "teaching-demo"
set = ["grains.count=600", "box.lx=10", "box.ly=5", "pour.time=5", "tilt.time=2", "pour.kn=2e5", "ramp.time=0"]
size = "640x360"
fps = 10
seconds = 4
sim_per_second = 0.5
output = "$work/demo.mp4"

[[action]]
at = 0.0
play = false
caption = "paused"

[[action]]
at = 1.0
orbit = 60
over = 0.5

[[action]]
at = 2.0
slider = "theta"
value = 30
over = 0.3

[[action]]
at = 2.5
play = true
key = "c"

[[action]]
at = 3.5
screenshot = "$work/shot.png"
TOML
if ! "$booming" --threads 1 explore --script "$work/demo.toml" -o "$work/out" > "$work/log" 2>&1; then
  echo "FAILED: the script did not run: $(tail -5 "$work/log")"
  exit 1
fi
if ! /usr/bin/python3 - "$work" <<'PY'
import json, subprocess, sys
import numpy as np
work = sys.argv[1]
meta = json.load(open(f"{work}/demo.json"))
state = meta["state"]
w, h = state["size"]
raw = subprocess.run(["ffmpeg", "-loglevel", "error", "-i", f"{work}/demo.mp4", "-f", "rawvideo", "-pix_fmt", "rgb24", "-"],
                     capture_output=True, check=True).stdout
frames = np.frombuffer(raw, np.uint8).reshape(-1, h, w, 3).astype(int)
streams = subprocess.run(["ffprobe", "-loglevel", "error", "-show_entries", "stream=codec_type", "-of", "csv=p=0",
                          f"{work}/demo.mp4"], capture_output=True, text=True, check=True).stdout.split()
duration = float(subprocess.run(["ffprobe", "-loglevel", "error", "-select_streams", "v", "-show_entries",
                                 "stream=duration", "-of", "csv=p=0", f"{work}/demo.mp4"],
                                capture_output=True, text=True, check=True).stdout.split()[0])
view = slice(int(0.4 * w), w)
def changed(a, b):
    return float((np.abs(frames[a][:, view] - frames[b][:, view]).sum(axis=2) > 40).mean())
checks = {
    "40 frames (4 s at 10 fps)": len(frames) == 40 and meta["frames"] == 40,
    "a video and an audio stream": sorted(streams) == ["audio", "video"],
    "4 s long at the script's 10 fps": abs(duration - 4.0) < 0.15,
    "paused: frames 2 and 9 alike": changed(2, 9) < 0.01,
    "the orbit turns the picture (frames 9, 17)": changed(9, 17) > 0.2,
    "orbit 60 degrees": abs(state["camera"]["orbit"] - 60) < 0.5,
    "the slider's theta, applied": abs(state["theta"] - 30) < 0.8 and abs(state["theta_applied"] - state["theta"]) < 1e-6,
    "the c key: colour vx": state["colour"] == "vx" and state["last_key"] == "c",
    "playing again, the bed moves (frames 31, 38)": state["playing"] and changed(31, 38) > 0.005,
    "the screenshot": state["screenshots"] == [f"{work}/shot.png"],
}
for name, ok in checks.items():
    print(("ok      " if ok else "FAILED: ") + name)
sys.exit(0 if all(checks.values()) else 1)
PY
then
  fail=1
fi
[ -s "$work/shot.png" ] || { echo "FAILED: no screenshot file"; fail=1; }

# An existing video is not replaced without --force; bad scripts name the problem; both exit with 2.
"$booming" explore --script "$work/demo.toml" -o "$work/out" > "$work/again" 2>&1
code=$?
if [ $code -ne 2 ] || ! grep -q "exists: pass --force" "$work/again"; then echo "FAILED: overwrite: exit $code: $(cat "$work/again")"; fail=1; fi
printf '[demo]\nseconds = 1\n[[action]]\nat = 0\ntilt = 3\n' > "$work/bad.toml"
"$booming" explore --script "$work/bad.toml" -o "$work/out" > "$work/bad" 2>&1
code=$?
if [ $code -ne 2 ] || ! grep -q "unknown action 'tilt'" "$work/bad"; then echo "FAILED: bad action: exit $code: $(cat "$work/bad")"; fail=1; fi
printf '[demo]\nsecond = 1\n' > "$work/bad2.toml"
"$booming" explore --script "$work/bad2.toml" -o "$work/out" > "$work/bad2" 2>&1
code=$?
if [ $code -ne 2 ] || ! grep -q "unknown key demo.second" "$work/bad2"; then echo "FAILED: bad key: exit $code: $(cat "$work/bad2")"; fail=1; fi
[ $fail -eq 0 ] && echo "explore script: the video shows every change"
exit $fail
