#!/usr/bin/env bash
# booming export: a run's state.h5 as a LAMMPS data file opens in LAMMPS (read_data) and as a LAMMPS dump
# is replayed by LAMMPS (rerun, after the velocities read from the data file were zeroed); both give the kinetic energy that h5py computes from state.h5. The
# extended XYZ export has one line per grain and the box in its header.
set -euo pipefail
booming=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
py=/usr/bin/python3
if ! command -v lmp >/dev/null; then echo "lmp (Debian package lammps) is missing: run scripts/setup"; exit 1; fi

"$booming" run lammps-chute --set run.steps=20 -o "$work/run" > /dev/null 2>&1
"$booming" export "$work/run" --format lammps-data -o "$work/state.data" > /dev/null
"$booming" export "$work/run" --format lammps-dump -o "$work/state.dump" > /dev/null
"$booming" export "$work/run" --format extxyz -o "$work/state.extxyz" > /dev/null
if "$booming" export "$work/run" --format extxyz -o "$work/state.extxyz" > /dev/null 2>&1; then
  echo "FAILED: export overwrote an existing file without --force"; exit 1
fi

ours=$("$py" - "$work/run/state.h5" <<'PY'
import h5py, numpy as np, sys
with h5py.File(sys.argv[1], "r") as f:
    v = f["particles/all/velocity/value"][0]; m = f["particles/all/mass"][()]
    print(repr(0.5 * float(np.sum(m[:, None] * v * v))))
PY
)
cat > "$work/in.check" <<IN
units lj
atom_style sphere
boundary p p f
read_data $work/state.data
thermo_style custom step atoms ke
thermo_modify norm no format float %.15g
run 0
velocity all set 0.0 0.0 0.0
rerun $work/state.dump dump x y z vx vy vz box no
IN
out=$(cd "$work" && lmp -in in.check -log none -echo none 2>&1)
read_ke=$(awk '$2 == "32000" {print $3; exit}' <<<"$out")
rerun_ke=$(awk '$2 == "32000" {k = $3} END {print k}' <<<"$out")
echo "kinetic energy: h5py $ours, LAMMPS read_data $read_ke, LAMMPS rerun $rerun_ke"
"$py" - "$ours" "$read_ke" "$rerun_ke" "$work/state.extxyz" <<'PY'
import sys
ours, read, rerun = map(float, sys.argv[1:4])
ok = abs(read - ours) <= 1e-9 * ours and abs(rerun - ours) <= 1e-9 * ours
lines = open(sys.argv[4]).read().splitlines()
ok = ok and int(lines[0]) == 32000 and len(lines) == 32002 and 'Lattice="' in lines[1] and 'pbc="T T F"' in lines[1]
print("exports open in LAMMPS with the same state: " + ("yes" if ok else "NO"))
sys.exit(0 if ok else 1)
PY
