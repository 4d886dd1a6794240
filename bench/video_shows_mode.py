#!/usr/bin/python3
"""Is the bed's lowest mode visible in a booming video? Decodes the MP4 (ffmpeg, not our decoder), takes the
mean red-minus-blue of horizontal slabs of the bed (grains coloured by vz: red up, blue down) frame by frame,
and checks over the ringing window (8 sqrt(d/g) from the flow's stop on) that every slab oscillates at the
bed's velocity frequency f_v from series.h5 within 5%, in phase across slabs (spread below 30 degrees), with an
amplitude that grows upward (each slab at least 0.9 times the one below, the top twice the bottom: the
colour scale saturates the top slabs). The phase is compared over the slabs whose amplitude is at least a quarter of the
largest (near the base the quarter wave's amplitude vanishes and its phase is noise); the spread over all
slabs is printed too. With --mode-filter (a video coloured by the band-passed vz, `--color mode`) the flashing
must be in phase over every slab, near the base too (spread below 30 degrees), and the top at least twice the
bottom; the slabs above the middle may level off (the quarter wave is flat within 11% over its top 40%, and
the filtered colours saturate there first). Usage: video_shows_mode.py RUN_DIR [VIDEO.mp4] [--mode-filter]"""
import json, subprocess, sys
import numpy as np
import h5py

args = [a for a in sys.argv[1:] if a != "--mode-filter"]
mode_filter = "--mode-filter" in sys.argv
run = args[0]
video = args[1] if len(args) > 1 else f"{run}/video.mp4"
side = json.load(open(video[:-4] + ".json"))
w, h = side["size"]
x0, x1 = side["view_columns"]
t0, t1 = side["simulated_time"]
# Decoded at most 480 pixels wide (the slabs average thousands of pixels either way).
scale = min(1.0, 480.0 / w)
sw, sh = int(round(w * scale / 2)) * 2, int(round(h * scale / 2)) * 2
raw = subprocess.run(["ffmpeg", "-v", "error", "-i", video, "-vf", f"scale={sw}:{sh}", "-f", "rawvideo",
                      "-pix_fmt", "rgb24", "-"], check=True, capture_output=True).stdout
frames = np.frombuffer(raw, np.uint8).reshape(-1, sh, sw, 3)[:, :, int(x0 * sw / w):int(x1 * sw / w), :]
n = frames.shape[0]
times = t0 + np.arange(n) * side["simulated_time_per_frame"]

# The bed: rows where most pixels are grains (not the dark background), above the gray base.
sample = frames[::max(1, n // 50)].astype(np.float32)
grain = sample.mean(axis=(0, 3)) > 90
rows = np.where(grain.mean(axis=1) > 0.5)[0]
chroma = np.abs(sample[..., 0] - sample[..., 2]).mean(axis=(0, 2))   # colourful rows (not the gray base)
rows = rows[chroma[rows] > 0.5 * np.median(chroma[rows])]
top, bottom = rows.min(), rows.max()
slabs = 5
edges = np.linspace(top, bottom, slabs + 1).astype(int)
# Mean red-minus-blue over the grain pixels of each slab and frame (the ragged surface's background gaps
# would otherwise dilute the top slab).
signal = np.zeros((slabs, n))
for i in range(n):
    f = frames[i].astype(np.float32)
    mask = f.mean(axis=2) > 60
    rb = (f[..., 0] - f[..., 2]) * mask
    for k in range(slabs):
        signal[k, i] = rb[edges[k]:edges[k + 1]].sum() / max(mask[edges[k]:edges[k + 1]].sum(), 1)

with h5py.File(f"{run}/series.h5", "r") as f:
    st = f["observables/vx_bed/time"][()]
    vx = f["observables/vx_bed/value"][()]
    vz = f["observables/vz_bed/value"][()]
moving = np.where(np.abs(vx) >= 1e-2)[0]
stop = st[moving[-1] + 1] if len(moving) else st[0]
window = (times >= stop) & (times < stop + 8.0)
swin = (st >= stop) & (st < stop + 8.0)
dt = side["simulated_time_per_frame"]

def peak(x, step, pad=16):
    x = x - np.polyval(np.polyfit(np.arange(len(x)), x, 1), np.arange(len(x)))
    X = np.fft.rfft(x * np.hanning(len(x)), pad * len(x))
    f = np.fft.rfftfreq(pad * len(x), step)
    band = (f > 1.0) & (f < 0.45 / step)
    k = np.argmax(np.where(band, np.abs(X), 0))
    return f[k], X

fv, _ = peak(vz[swin], st[1] - st[0])
result = {"stop_time": float(stop), "f_v_series": float(fv), "slabs": []}
ok = True
phases, amplitudes = [], []
for k in range(slabs):
    fk, X = peak(signal[k][window], dt)
    # amplitude and phase at the series' f_v, by projection onto the tone
    tt = times[window]
    z = (signal[k][window] - signal[k][window].mean()) * np.exp(-2j * np.pi * fv * tt)
    c = z.mean()
    phases.append(np.angle(c, deg=True))
    amplitudes.append(abs(c))
    result["slabs"].append({"slab_from_top": k, "frequency": float(fk), "amplitude": float(abs(c)),
                            "phase_deg": float(np.angle(c, deg=True))})
    ok = ok and abs(fk - fv) <= 0.05 * fv
def spread_of(ps):
    return max(abs((p - q + 180) % 360 - 180) for p in ps for q in ps)
strong = [p for p, a in zip(phases, amplitudes) if a >= 0.25 * max(amplitudes)]
spread = spread_of(strong)
result["phase_spread_all_slabs_deg"] = float(spread_of(phases))
result["slabs_in_phase_check"] = len(strong)
# Upward growth: no slab weaker than 0.9 times the one below it (the colour scale saturates the top slabs,
# which flattens the profile there without reversing it), and the top at least twice the bottom.
growing = all(amplitudes[k] >= 0.9 * amplitudes[k + 1] for k in range(slabs - 1)) and \
    amplitudes[0] >= 2.0 * amplitudes[-1]
if mode_filter:
    spread = spread_of(phases)
    lower = range(slabs // 2, slabs - 1)  # from the middle slab down: strictly growing upward
    growing = amplitudes[0] >= 2.0 * amplitudes[-1] and all(amplitudes[k] >= amplitudes[k + 1] for k in lower)
result.update({"phase_spread_deg": float(spread), "amplitude_grows_upward": bool(growing)})
ok = ok and spread < 30 and growing
result["visible"] = bool(ok)
print(json.dumps(result, indent=1))
sys.exit(0 if ok else 1)
