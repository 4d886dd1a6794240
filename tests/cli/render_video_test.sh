#!/usr/bin/env bash
# booming render: a small run's trajectory becomes an MP4 that ffprobe (not our decoder) reads with one
# H.264 stream of the right frame count and size and one AAC soundtrack as long as the picture, with its
# JSON sidecar; bad render options exit 2.
set -euo pipefail
booming=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$booming" run teaching-demo --set grains.count=600 --set box.lx=8 --set box.ly=8 --set pour.time=4 \
  --set tilt.time=2 --set run.time=1 --set output.frame_interval=0.05 -o "$work/run" > /dev/null 2>&1
"$booming" render "$work/run" --size 320x180 --camera oblique --audio > /dev/null 2>&1
probe=$(ffprobe -v error -select_streams v -count_frames -show_entries stream=codec_name,width,height,nb_read_frames \
        -of csv=p=0 "$work/run/video.mp4")
echo "ffprobe: $probe"
[ "$probe" = "h264,320,180,20" ] || { echo "FAILED: expected h264,320,180,20"; exit 1; }
audio=$(ffprobe -v error -select_streams a -show_entries stream=codec_name,sample_rate,duration -of csv=p=0 "$work/run/video.mp4")
video=$(ffprobe -v error -select_streams v -show_entries stream=duration -of csv=p=0 "$work/run/video.mp4")
echo "ffprobe audio: $audio; video duration $video"
python3 -c "
import sys
codec, rate, dur = '$audio'.split(',')
ok = codec == 'aac' and rate == '48000' and abs(float(dur) - float('$video')) < 0.01
sys.exit(0 if ok else 1)" || { echo "FAILED: expected one AAC 48 kHz stream as long as the video"; exit 1; }
grep -q '"frames": 20' "$work/run/video.json" || { echo "FAILED: sidecar"; exit 1; }
# Sonify the same run: audified FLAC (24-bit, 2 s), and the extrapolated tone, whose WAV peaks where its
# sidecar says (the scaling law), 3 s long, unclipped.
"$booming" analyse "$work/run" > /dev/null
"$booming" sonify "$work/run" --duration 2 -o "$work/run/audify.flac" > /dev/null
flac=$(ffprobe -v error -show_entries stream=codec_name,sample_rate,bits_per_raw_sample,duration -of csv=p=0 "$work/run/audify.flac")
[ "$flac" = "flac,48000,2.000000,24" ] || { echo "FAILED: FLAC is $flac"; exit 1; }
"$booming" sonify "$work/run" --mode extrapolate --softer 20 -o "$work/run/ext.wav" > /dev/null
/usr/bin/python3 - "$work/run/ext.wav" "$work/run/ext.json" <<'PY'
import json, struct, sys
import numpy as np
raw = open(sys.argv[1], "rb").read()
at = raw.find(b"data")
n = struct.unpack("<I", raw[at + 4:at + 8])[0]
x = np.frombuffer(raw[at + 8:at + 8 + n], "<f4")
side = json.load(open(sys.argv[2]))
want = side["partials_hz"][0]
law = side["measured_frequency"] * (side["target_kn"] / side["measured_kn"]) ** 0.5 * side["measured_layers"] / side["target_layers"]
X = np.abs(np.fft.rfft(x * np.hanning(len(x)), 8 * len(x)))
f = np.fft.rfftfreq(8 * len(x), 1 / 48000)
got = f[np.argmax(X)]
ok = len(x) == 3 * 48000 and abs(x).max() <= 0.9 + 1e-6 and abs(got - want) < 0.01 * want and \
    abs(want - law * side["hz_per_sqrt_g_over_d"]) < 1e-4 * want  # the sidecar prints 6 digits
print(f"extrapolated tone: {got:.2f} Hz, sidecar {want:.2f} Hz, law {law * side['hz_per_sqrt_g_over_d']:.2f} Hz: " + ("ok" if ok else "FAILED"))
sys.exit(0 if ok else 1)
PY
set +e
"$booming" render "$work/run" > /dev/null 2>&1; code=$?
[ $code -eq 2 ] || { echo "FAILED: overwriting without --force exited $code"; exit 1; }
"$booming" render "$work/run" --camera sideways --force > /dev/null 2>&1; code=$?
[ $code -eq 2 ] || { echo "FAILED: a bad camera exited $code"; exit 1; }
echo "render: video and sidecar ok"
# The same small scene simulated and rendered in one pipeline (booming render SCENE): the run's folder is
# complete, the video has a frame per trajectory frame, an AAC track as long as it, and a sidecar that names
# the pipeline; rendering the finished folder afterwards gives the same frame count. A scene that writes no
# frames is refused (exit 2) before anything runs.
small=(--set grains.count=600 --set box.lx=8 --set box.ly=8 --set pour.time=4 --set tilt.time=2 --set run.time=1
       --set output.frame_interval=0.05)
"$booming" render teaching-demo "${small[@]}" --run-dir "$work/live" --size 320x180 --audio > "$work/live.log" 2>&1 ||
  { cat "$work/live.log"; echo "FAILED: booming render SCENE"; exit 1; }
for f in state.h5 series.h5 trajectory.h5 summary.json video.mp4 video.json; do
  [ -f "$work/live/$f" ] || { echo "FAILED: the pipeline left no $f"; exit 1; }
done
live=$(ffprobe -v error -select_streams v -count_frames -show_entries stream=nb_read_frames -of csv=p=0 "$work/live/video.mp4")
liveaudio=$(ffprobe -v error -select_streams a -show_entries stream=codec_name -of csv=p=0 "$work/live/video.mp4")
echo "pipeline: $live frames, audio $liveaudio; $(grep pipeline: "$work/live.log")"
[ "$live" = 20 ] && [ "$liveaudio" = aac ] || { echo "FAILED: expected 20 frames and an AAC track"; exit 1; }
grep -q '"source": "scene teaching-demo (simulated and rendered in one pipeline)"' "$work/live/video.json" ||
  { echo "FAILED: the sidecar does not name the pipeline"; exit 1; }
"$booming" render "$work/live" -o "$work/live/again.mp4" --size 320x180 --color mode > /dev/null 2>&1
again=$(ffprobe -v error -select_streams v -count_frames -show_entries stream=nb_read_frames -of csv=p=0 "$work/live/again.mp4")
[ "$again" = "$live" ] || { echo "FAILED: the folder renders $again frames, the pipeline $live"; exit 1; }
grep -q 'band-passed' "$work/live/again.json" || { echo "FAILED: the mode filter's sidecar"; exit 1; }
set +e
"$booming" render teaching-demo --set output.frame_interval=0 --run-dir "$work/none" > "$work/none.log" 2>&1
code=$?
set -e
[ "$code" = 2 ] && grep -q "output.frame_interval" "$work/none.log" && [ ! -e "$work/none" ] ||
  { cat "$work/none.log"; echo "FAILED: a scene without frames: exit $code"; exit 1; }
echo "render SCENE: ok"
