#!/usr/bin/env python3
"""Compares the LAMMPS and booming ensembles of bench/lammps_long_run.sh: the mean kinetic energy per mobile
grain and the downslope velocity profile (1 d bins), each averaged over the run; ensemble mean +- standard
error on each side; agreement when the difference is within 2 combined standard errors (the profile: the
fraction of filled bins that agree, and chi^2 per bin). Prints a markdown report."""
import sys

import h5py
import numpy as np

work, members = sys.argv[1], int(sys.argv[2])


def lammps_ke(path):
    rows = [l.split() for l in open(path) if l.strip() and not l.startswith("#")]
    return float(np.mean([float(r[1]) for r in rows]))


def lammps_profile(path):
    lines = [l.split() for l in open(path) if l.strip() and not l.startswith("#")]
    # "timestep nchunks total" then nchunks rows "chunk coord ncount vx"
    n = int(lines[0][1])
    rows = lines[1:1 + n]
    return np.array([float(r[1]) for r in rows]), np.array([float(r[3]) for r in rows]), np.array([float(r[2]) for r in rows])


def booming_run(path):
    with h5py.File(path + "/series.h5", "r") as f:
        ke = float(np.mean(f["observables/ke_translational/value"][:]))
        vx = f["observables/vx_layers/value"][:].mean(axis=0)
    return ke, vx


lk, lp, bk, bp = [], [], [], []
for s in range(1, members + 1):
    lk.append(lammps_ke(f"{work}/lammps-{s}/ke.txt"))
    z, vx, count = lammps_profile(f"{work}/lammps-{s}/profile.txt")
    lp.append((vx, count))
    ke, prof = booming_run(f"{work}/booming-{s}")
    bk.append(ke)
    bp.append(prof)


def stats(values):
    values = np.asarray(values, float)
    return values.mean(axis=0), values.std(axis=0, ddof=1) / np.sqrt(len(values))


kl, el = stats(lk)
kb, eb = stats(bk)
sigma = np.hypot(el, eb)
print(f"# Long-run agreement with LAMMPS ({members} members each)\n")
print("| quantity | LAMMPS | booming | difference / combined s.e. | |\n| --- | --- | --- | --- | --- |")
print(f"| mean KE per mobile grain (m g d) | {kl:.4f} +- {el:.4f} | {kb:.4f} +- {eb:.4f} | {(kb - kl) / sigma:+.2f} | "
      f"{'agrees' if abs(kb - kl) <= 2 * sigma else '**disagrees**'} |")
bins = min(len(lp[0][0]), len(bp[0]))
vl, sl = stats([v[:bins] for v, _ in lp])
vb, sb = stats([p[:bins] for p in bp])
filled = np.min([c[:bins] for _, c in lp], axis=0) > 5
s = np.hypot(sl, sb)
ok = np.abs(vb - vl) <= 2 * s
chi2 = np.mean(((vb - vl) / s)[filled] ** 2)
print(f"| vx profile, {filled.sum()} filled 1 d bins | | | chi^2 per bin {chi2:.2f} | "
      f"{ok[filled].sum()} of {filled.sum()} within 2 s.e. |\n")
print("| z (d) | LAMMPS vx | booming vx | difference / s.e. |\n| --- | --- | --- | --- |")
for k in np.nonzero(filled)[0]:
    print(f"| {k + 0.5:.1f} | {vl[k]:.3f} +- {sl[k]:.3f} | {vb[k]:.3f} +- {sb[k]:.3f} | {(vb[k] - vl[k]) / s[k]:+.2f} |")
