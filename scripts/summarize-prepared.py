#!/usr/bin/python3
"""Summarises how steady a prepared state's flow was: the mean vx_bed of consecutive 25 sqrt(d/g) windows of
its preparation's series.h5 files (the first run and any extensions, in time order) and the trend of the last
four (100 sqrt(d/g)), into NAME.json beside the shipped state. Steady means that the least-squares line through
the last four window means changes by less than 1% of their mean per window (or a bed at rest, |vx| < 1e-2). With --append, the windows already in OUT.json are kept
and the series' windows added after them (an extension of a shipped state whose first series is gone).
Usage: summarize-prepared.py [--append] OUT.json SERIES.h5..."""
import json, os, sys
import h5py
import numpy as np

args = sys.argv[1:]
append = args and args[0] == "--append"
if append:
    args = args[1:]
out, series = args[0], args[1:]
windows, start, end = [], None, None
if append:
    before = json.load(open(out))
    windows, start, end = before["windows_start_and_mean_vx_bed"], before["start_time"], before["end_time"]
for path in series:
    with h5py.File(path, "r") as f:
        t = f["observables/vx_bed/time"][:]
        vx = f["observables/vx_bed/value"][:]
    start = float(t[0]) if start is None else start
    end = float(t[-1] + (t[1] - t[0]))
    # Windows of 25 sqrt(d/g) from the series' first sample; the samples are 1/37 sqrt(d/g) apart, so a window
    # that ends within 0.1 of the last sample is whole.
    for a in np.arange(t[0], t[-1] - 24.9, 25.0):
        m = (t >= a) & (t < a + 25.0)
        windows.append([float(a), float(vx[m].mean())])
last = windows[-1][1]
recent = np.array([w[1] for w in windows[-4:]])
# The trend per 25 sqrt(d/g) window, relative to the windows' mean (needs four windows).
change = float(np.polyfit(np.arange(len(recent)), recent, 1)[0] / recent.mean()) if len(recent) == 4 and abs(recent.mean()) > 1e-12 else float("nan")
steady = bool(abs(change) < 0.01 or abs(last) < 1e-2)
# Written to a temporary name, then renamed: a crash never loses the windows (the first series may be gone).
tmp = out + ".tmp"
json.dump({"windows_start_and_mean_vx_bed": windows, "last_mean_vx_bed": last, "last_change": change, "steady": bool(steady),
           "criterion": "the least-squares line through the mean vx_bed of the last four 25 sqrt(d/g) windows changes by less than 1% of their mean per window (or |vx_bed| < 1e-2)",
           "start_time": start, "end_time": end, "time_at_theta_20": end - start,
           "theta_deg": 20, "kn": 2e4}, open(tmp, "w"), indent=1)
os.replace(tmp, out)
print(f"{out}: {end - start:.0f} sqrt(d/g) at theta = 20, last window vx_bed {last:.3f}, "
      f"trend {100 * change:+.1f}% per 25 sqrt(d/g) over the last 100: " + ("steady" if steady else "NOT steady"))
