#!/usr/bin/python3
"""Summarises how steady a prepared state's flow was: the mean vx_bed of consecutive 25 sqrt(d/g) windows of
its preparation run's series.h5 and the relative change between the last two, into NAME.json beside the
shipped state. Steady means a change below 2% between the last two windows (or a bed at rest, |vx| < 1e-2).
Usage: summarize-prepared.py SERIES.h5 OUT.json"""
import json, sys
import h5py
import numpy as np

series, out = sys.argv[1], sys.argv[2]
with h5py.File(series, "r") as f:
    t = f["observables/vx_bed/time"][:]
    vx = f["observables/vx_bed/value"][:]
windows = []
for a in np.arange(t[0], t[-1] - 24.999, 25.0):
    m = (t >= a) & (t < a + 25.0)
    windows.append([float(a), float(vx[m].mean())])
last, before = windows[-1][1], windows[-2][1]
change = (last - before) / before if abs(before) > 1e-12 else 0.0
steady = abs(change) < 0.02 or abs(last) < 1e-2
json.dump({"windows_start_and_mean_vx_bed": windows, "last_mean_vx_bed": last, "last_change": change, "steady": bool(steady),
           "criterion": "mean vx_bed of the last two 25 sqrt(d/g) windows within 2% (or |vx_bed| < 1e-2)",
           "theta_deg": 20, "kn": 2e4}, open(out, "w"), indent=1)
print(f"{out}: last window vx_bed {last:.3f}, change {100 * change:+.1f}% per 25 sqrt(d/g): "
      + ("steady" if steady else "NOT steady"))
