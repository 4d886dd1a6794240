#!/usr/bin/env python3
"""Compares the LAMMPS and booming ensembles of bench/lammps_long_run.sh: the mean kinetic energy per mobile
grain and the downslope velocity profile (1 d bins), each averaged over the run; ensemble mean +- standard
error on each side. Agreement: Welch's t-test at 95% (the standard errors come from a few members each, so the
critical t is that of Welch's degrees of freedom, not 2); the profile: the fraction of filled bins that agree,
the largest difference relative to vx. Prints a markdown report."""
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


# Two-sided 95% critical values of Student's t by degrees of freedom.
T95 = {1: 12.71, 2: 4.30, 3: 3.18, 4: 2.78, 5: 2.57, 6: 2.45, 7: 2.36, 8: 2.31, 9: 2.26, 10: 2.23, 20: 2.09, 1000: 1.96}


def critical(dof):
    keys = sorted(T95)
    below = max([k for k in keys if k <= max(1.0, dof)])
    return T95[below]


def welch(sa, sb):
    """Degrees of freedom of the difference of two means with standard errors sa, sb from `members` each."""
    n = members
    num = (sa ** 2 + sb ** 2) ** 2
    den = sa ** 4 / (n - 1) + sb ** 4 / (n - 1)
    return np.where(den > 0, num / np.maximum(den, 1e-300), 1000.0)


kl, el = stats(lk)
kb, eb = stats(bk)
sigma = np.hypot(el, eb)
kdof = float(welch(el, eb))
print(f"# Long-run agreement with LAMMPS ({members} members each)\n")
print("| quantity | LAMMPS | booming | difference / combined s.e. | |\n| --- | --- | --- | --- | --- |")
print(f"| mean KE per mobile grain (m g d) | {kl:.4f} +- {el:.4f} | {kb:.4f} +- {eb:.4f} | {(kb - kl) / sigma:+.2f} "
      f"(Welch dof {kdof:.1f}, 95%: {critical(kdof):.2f}); relative {(kb - kl) / kl:+.1e} | "
      f"{'agrees' if abs(kb - kl) <= critical(kdof) * sigma else '**disagrees**'} |")
bins = min(len(lp[0][0]), len(bp[0]))
vl, sl = stats([v[:bins] for v, _ in lp])
vb, sb = stats([p[:bins] for p in bp])
filled = np.min([c[:bins] for _, c in lp], axis=0) > 5
s = np.hypot(sl, sb)
dof = welch(sl, sb)
crit = np.array([critical(d) for d in np.atleast_1d(dof)])
ok = np.abs(vb - vl) <= crit * s
moving = filled & (np.abs(vl) > 0.1)
worst = np.max(np.abs(vb - vl)[moving] / np.abs(vl)[moving])
print(f"| vx profile, {filled.sum()} filled 1 d bins | | | largest difference {np.max(np.abs(vb - vl)[filled]):.3f} sqrt(gd), "
      f"{100 * worst:.2f}% of vx where vx > 0.1 | {ok[filled].sum()} of {filled.sum()} within Welch's 95% |\n")
print("| z (d) | LAMMPS vx | booming vx | difference / s.e. |\n| --- | --- | --- | --- |")
for k in np.nonzero(filled)[0]:
    print(f"| {k + 0.5:.1f} | {vl[k]:.3f} +- {sl[k]:.3f} | {vb[k]:.3f} +- {sb[k]:.3f} | {(vb[k] - vl[k]) / s[k]:+.2f} |")
