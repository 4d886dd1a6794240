#!/usr/bin/env bash
# booming sonify on a short real run (a small teaching-demo bed that stops and rings): at d = 100, 200 and
# 500 um, the audify, synth and extrapolate clips are their tone. Read back from each WAV (numpy, not our
# code), at least 50% of the power lies within a factor 1.4 of the tone the sidecar names and less than 20%
# below 100 Hz (the looped audify of before held 2% and 97%; a correct clip holds more than 80% and under 1%),
# as the sidecar says within 0.01; the sidecar's loudness is the -23 LUFS target; each clip has its
# spectrogram PNG; and audify honours --from / --length as analyse does (the record runs from t = 19 to 31).
# One engine thread (the results do not depend on it): on a busy machine two OpenMP threads spin against each
# other; so about 30 s.
set -euo pipefail
booming=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$booming" --threads 1 run teaching-demo --set grains.count=600 --set box.lx=8 --set box.ly=8 --set pour.time=6 --set tilt.time=3 \
  --set run.time=12 --set output.frame_interval=0 -o "$work/run" > "$work/run.log" 2>&1 || { cat "$work/run.log"; exit 1; }
"$booming" analyse "$work/run" > /dev/null
for d in 100e-6 200e-6 500e-6; do
  for mode in audify synth extrapolate; do
    "$booming" sonify "$work/run" --mode "$mode" --diameter "$d" --duration 2 -o "$work/run/$mode-$d.wav" > /dev/null
  done
done
"$booming" sonify "$work/run" --from 22 --length 6 --duration 2 -o "$work/run/window.wav" > /dev/null
/usr/bin/python3 - "$work/run" <<'PY'
import json, os, struct, sys
import numpy as np
run = sys.argv[1]

def samples(path):
    raw = open(path, "rb").read()
    at = raw.find(b"data")
    n = struct.unpack("<I", raw[at + 4:at + 8])[0]
    return np.frombuffer(raw[at + 8:at + 8 + n], "<f4").astype(float)

def shares(x, tone, rate=48000):
    # Welch: Hann segments of 16384 samples, half overlapping, nothing detrended.
    n = 16384
    w = np.hanning(n + 1)[:-1]
    p = sum(np.abs(np.fft.rfft(x[s:s + n] * w)) ** 2 for s in range(0, len(x) - n + 1, n // 2))
    f = np.fft.rfftfreq(n, 1 / rate)
    return p[(f >= tone / 1.4) & (f < tone * 1.4)].sum() / p.sum(), p[f < 100].sum() / p.sum()

ok = True
for d in ["100e-6", "200e-6", "500e-6"]:
    for mode in ["audify", "synth", "extrapolate"]:
        stem = f"{run}/{mode}-{d}"
        side = json.load(open(stem + ".json"))
        near, below = shares(samples(stem + ".wav"), side["tone_hz"])
        agree = abs(near - side["power_share_near_tone"]) < 0.01 and abs(below - side["power_share_below_100hz"]) < 0.01
        loud = abs(side["loudness"]["measured_lufs"] - side["loudness"]["target_lufs"]) < 0.1 or side["loudness"]["peak_limited"]
        picture = os.path.getsize(f"{stem}-spectrogram.png") > 0 and side["spectrogram"] == os.path.basename(stem) + "-spectrogram.png"
        good = near >= 0.5 and below < 0.2 and side["tone_hz"] > 140 and agree and loud and picture
        ok = ok and good
        print(f"{mode:11s} d = {d}: tone {side['tone_hz']:7.1f} Hz, {100 * near:5.1f}% near it (>= 50), {100 * below:5.2f}% "
              f"below 100 Hz (< 20), sidecar {'agrees' if agree else 'DISAGREES'}, {side['loudness']['measured_lufs']} LUFS, "
              f"spectrogram {'written' if picture else 'MISSING'}: " + ("ok" if good else "FAILED"))
# synth and extrapolate take the mode where audify listens: synth's tone is audify's, and both say the window.
for d in ["100e-6", "200e-6", "500e-6"]:
    a, s = (json.load(open(f"{run}/{m}-{d}.json")) for m in ("audify", "synth"))
    same = abs(a["tone_hz"] - s["tone_hz"]) <= 1e-5 * a["tone_hz"] and a["window"]["from"] == s["window"]["from"]
    ok = ok and same
    print(f"synth at d = {d}: tone {s['tone_hz']:.1f} Hz, audify's {a['tone_hz']:.1f} Hz, window from {s['window']['from']}: "
          + ("the same mode" if same else "FAILED: another peak"))
w = json.load(open(f"{run}/window.json"))
given = w["window"]["rule"] == "as given" and abs(w["window"]["from"] - 22) < 0.05 and abs(w["window"]["to"] - 28) < 0.05
print(f"--from 22 --length 6: window {w['window']['from']:.2f} .. {w['window']['to']:.2f} ({w['window']['rule']}): "
      + ("ok" if given else "FAILED"))
sys.exit(0 if ok and given else 1)
PY
