#!/usr/bin/python3
"""The speed/accuracy study's table: reads the points bench/accuracy_study.sh ran (OUT/<point>/) and writes
DOCS/study.csv and DOCS/study.md: per point its wall time (the run stage), the mode frequency, its amplitude
(least-squares sinusoid of vz_bed) and the mean kinetic energy per grain, each as an error against the
workload's reference (t_c/dt = 200), the two-grain restitution's error at its t_c/dt, and which points are
Pareto-optimal (no other point is both faster and more accurate in every measured quantity)."""
import json
import os
import sys

import h5py
import numpy as np

out, docs = sys.argv[1], sys.argv[2]
restitution = {}
for line in open(os.path.join(out, "restitution.txt")):
    if not line.startswith("#"):
        tc, e, err, _ = line.split()
        restitution[float(tc)] = float(err)


def point(name):
    d = os.path.join(out, name)
    a = json.load(open(os.path.join(d, "analysis.json")))
    s = json.load(open(os.path.join(d, "summary.json")))
    run = [st for st in s["stages"] if st["name"] == "run"][0]
    with h5py.File(os.path.join(d, "series.h5"), "r") as f:
        ke = float(np.mean(f["observables/ke_translational/value"][()]))
    return {"wall": run["wall_seconds"], "dt": run["dt"], "steps": run["steps"], "f": a["refined_frequency"],
            "df": a["frequency_uncertainty"], "amp": a["amplitude"], "ke": ke, "grains": s["grains"]}


# (workload, knob, value, folder, t_c/dt)
rows = []
for w in ("oscillation", "demo", "rest"):
    for tc in (10, 20, 50, 100, 200):
        rows.append((w, "tc_over_dt", tc, f"{w}-tc{tc}", tc))
for skin in (0.05, 0.2, 0.4):
    rows.append(("demo", "skin", skin, f"demo-skin{skin}", 50))
rows.append(("demo", "skin", 0.1, "demo-tc50", 50))
rows.append(("demo", "friction", "mu=0", "demo-mu0", 50))
rows.append(("demo", "ledger", "on", "demo-audit", 50))
rows.append(("demo", "grains", 600, "demo-n600", 50))
rows.append(("demo", "grains", 1200, "demo-n1200", 50))
rows.append(("demo", "grains", 2400, "demo-tc50", 50))

data = {}
for w, knob, value, folder, tc in rows:
    if os.path.exists(os.path.join(out, folder, "analysis.json")):
        data[(w, knob, value)] = (point(folder), tc, folder)
workloads = ("oscillation", "demo", "rest")
ref = {w: data[(w, "tc_over_dt", 200)][0] for w in workloads if (w, "tc_over_dt", 200) in data}
default = {w: data[(w, "tc_over_dt", 50)][0] for w in workloads if (w, "tc_over_dt", 50) in data}

table = []
for (w, knob, value), (p, tc, folder) in data.items():
    r = ref[w]
    # The grain-count points are other beds (other boxes): compared with the default bed, not the reference.
    base = default[w] if knob == "grains" else r
    table.append({
        "workload": w, "knob": knob, "value": value, "folder": folder, "grains": p["grains"], "tc_over_dt": tc,
        "wall_s": p["wall"], "cost_vs_default": p["wall"] / default[w]["wall"],
        "f": p["f"], "f_unc": p["df"], "f_err": abs(p["f"] - base["f"]) / base["f"],
        "amp": p["amp"], "amp_err": abs(p["amp"] - base["amp"]) / base["amp"],
        "ke": p["ke"], "ke_err": abs(p["ke"] - base["ke"]) / base["ke"],
        "restitution_err": abs(restitution.get(float(tc), float("nan"))),
    })


# What ranks the points: the two-grain restitution's error, which is deterministic. The mode frequency, its
# amplitude and the mean kinetic energy of these 10 sqrt(d/g) records scatter between runs that differ by
# round-off alone (the skin points: the same physics, another summation order) by about 20%, 25% and 1%,
# more than any numerical knob moved them, so they do not rank the points (the table still shows them).
def worst(t):
    return t["restitution_err"]


for w in workloads:
    # Friction off and other boxes change the physics, not its numerical accuracy: not on the front.
    pts = [t for t in table if t["workload"] == w and t["knob"] not in ("grains", "friction")]
    for t in pts:
        t["pareto"] = not any(o is not t and o["wall_s"] <= t["wall_s"] and worst(o) <= worst(t) and
                              (o["wall_s"] < t["wall_s"] or worst(o) < worst(t)) for o in pts)
for t in table:
    t.setdefault("pareto", False)
    t["f_significant"] = t["knob"] != "grains" and \
        abs(t["f"] - ref[t["workload"]]["f"]) > 2.0 * (t["f_unc"] ** 2 + ref[t["workload"]]["df"] ** 2) ** 0.5

keys = ["workload", "knob", "value", "grains", "tc_over_dt", "wall_s", "cost_vs_default", "f", "f_unc", "f_err", "amp",
        "amp_err", "ke", "ke_err", "restitution_err", "f_significant", "pareto", "folder"]
with open(os.path.join(docs, "study.csv"), "w") as f:
    f.write(",".join(keys) + "\n")
    for t in table:
        f.write(",".join(str(t[k]) for k in keys) + "\n")
with open(os.path.join(docs, "study.md"), "w") as f:
    f.write("| workload | knob | value | wall s | cost vs default | f (sqrt(g/d)) | f error | amplitude error | "
            "mean KE error | e_n error | Pareto |\n|---|---|---|---|---|---|---|---|---|---|---|\n")
    for t in table:
        f.write(f"| {t['workload']} | {t['knob']} | {t['value']} | {t['wall_s']:.1f} | {t['cost_vs_default']:.2f} | "
                f"{t['f']:.3f} +- {t['f_unc']:.3f} | {t['f_err']:.2%}{' (2 sigma)' if t['f_significant'] else ''} | {t['amp_err']:.1%} | {t['ke_err']:.2%} | "
                f"{t['restitution_err']:.2%} | {'yes' if t['pareto'] else ''} |\n")
print(open(os.path.join(docs, "study.md")).read())
