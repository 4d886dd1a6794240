#!/usr/bin/env bash
# The main job's scene does what it is for: in its record the bed's mean vertical velocity has a spectral
# peak at least 10 times its background, and the vertical velocities of a layer near the bottom and a layer
# near the top are coherent (>= 0.8) at that frequency; every layer above the lowest moves within 30 degrees
# of the top layer's phase with an amplitude that grows upward (the lowest mode), and the analysis wrote
# spectrum.h5 and its three plots; and in its video (decoded back from the MP4) the
# slabs of the bed flash at that frequency within 5%, in phase, more strongly upward
# (bench/video_shows_mode.py); and in its mode-filtered video (--color mode) in phase over every slab.
set -euo pipefail
booming=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$booming" run teaching-demo -o "$work/demo" > "$work/run.log" 2>&1 || { cat "$work/run.log"; exit 1; }
"$booming" analyse "$work/demo"
for f in spectrum.h5 ke_time.png spectra.png spectrogram.png mode_shape.png; do
  [ -s "$work/demo/$f" ] || { echo "FAILED: analyse wrote no $f"; exit 1; }
done
/usr/bin/python3 - "$work/demo/analysis.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1]))
ok = a["peak_ratio"] >= 10 and a["coherence_bottom_top"] >= 0.8
print(f"teaching-demo: peak {a['peak_ratio']:.1f} x background (>= 10), coherence {a['coherence_bottom_top']:.3f} "
      f"(>= 0.8) at f = {a['peak_frequency']:.3f} sqrt(g/d): " + ("ok" if ok else "FAILED"))
shape = a["mode_shape"]
phases = [l["phase_deg"] for l in shape[1:]]
amps = [l["amplitude"] for l in shape]
lowest = all(abs(p) < 30 for p in phases) and all(b > a_ for a_, b in zip(amps, amps[1:]))
print(f"mode shape: phases {[round(p) for p in phases]} deg, amplitudes {[round(x, 2) for x in amps]}: "
      + ("the lowest mode" if lowest else "FAILED"))
ok = ok and lowest
sys.exit(0 if ok else 1)
PY
"$booming" render "$work/demo" --size 640x360 > "$work/render.log" 2>&1 || { cat "$work/render.log"; exit 1; }
/usr/bin/python3 "$(dirname "$0")/../../bench/video_shows_mode.py" "$work/demo" > "$work/visible.json" ||
  { cat "$work/visible.json"; echo "FAILED: the mode is not visible in the video"; exit 1; }
/usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(f\"video: slabs at {[round(s['frequency'],3) for s in d['slabs']]} vs f_v {d['f_v_series']:.3f}, phase spread {d['phase_spread_deg']:.1f} deg, amplitude grows upward: {d['amplitude_grows_upward']}\")" "$work/visible.json"
"$booming" render "$work/demo" --size 640x360 --color mode -o "$work/demo/mode.mp4" > "$work/render.log" 2>&1 ||
  { cat "$work/render.log"; exit 1; }
/usr/bin/python3 "$(dirname "$0")/../../bench/video_shows_mode.py" "$work/demo" "$work/demo/mode.mp4" --mode-filter \
  > "$work/mode.json" || { cat "$work/mode.json"; echo "FAILED: the mode filter does not show the mode"; exit 1; }
/usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(f\"mode filter: slabs at {[round(s['frequency'],3) for s in d['slabs']]} vs f_v {d['f_v_series']:.3f}, phase spread over all slabs {d['phase_spread_deg']:.1f} deg, amplitudes {[round(s['amplitude'],2) for s in d['slabs']]}\")" "$work/mode.json"
