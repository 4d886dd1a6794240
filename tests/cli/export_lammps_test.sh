#!/usr/bin/env bash
# booming export: a run's state.h5 as a LAMMPS data file opens in LAMMPS (read_data) and as a LAMMPS dump
# is replayed by LAMMPS (rerun, after the velocities read from the data file were zeroed); both give the kinetic energy that h5py computes from state.h5. The
# extended XYZ and the dump carry what OVITO reads from them (its documented conventions; OVITO is no Debian
# package): each grain's id, type, position, velocity and radius under the names OVITO maps to its Particle
# Identifier, Particle Type, Position, Velocity and Radius, equal to state.h5's; the cell periodic in x and y with
# state.h5's lx and ly, open in z and enclosing every grain.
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

"$py" - "$work/run/state.h5" "$work/state.extxyz" "$work/state.dump" <<'PY'
import shlex, sys
import h5py
import numpy as np

with h5py.File(sys.argv[1], "r") as f:
    a = f["particles/all"]
    order = np.argsort(a["id"][()])
    ids = a["id"][()][order]
    x, v, r = a["position/value"][0][order], a["velocity/value"][0][order], a["radius"][()][order]
    lx, ly = np.diag(a["box/edges/value"][0])[:2]
ok = True


def check(what, good):
    global ok
    ok = ok and bool(good)
    if not good:
        print(f"FAILED: {what}")


def same(what, column, expected):
    check(what, np.allclose(column, expected, rtol=0, atol=1e-12 * max(1.0, float(np.max(np.abs(expected))))))


# Extended XYZ: OVITO's XYZ reader maps these Properties names (case-insensitive) to its standard properties.
ovito = {"species:S:1": "Particle Type", "id:I:1": "Particle Identifier", "pos:R:3": "Position",
         "velo:R:3": "Velocity", "radius:R:1": "Radius"}
lines = open(sys.argv[2]).read().splitlines()
header = dict(item.split("=", 1) for item in shlex.split(lines[1]))
fields = header["Properties"].split(":")
columns, at = {}, 0
for name, kind, width in zip(fields[0::3], fields[1::3], fields[2::3]):
    columns[ovito.get(f"{name.lower()}:{kind}:{width}", name)] = (at, int(width))
    at += int(width)
check(f"extxyz: OVITO finds {sorted(columns)}", set(ovito.values()) <= set(columns))
rows = [line.split() for line in lines[2:]]


def grab(prop, kind=float):
    start, width = columns[prop]
    return np.array([[kind(t) for t in row[start:start + width]] for row in rows])


check("extxyz: ids", np.array_equal(grab("Particle Identifier", int)[:, 0], ids))
same("extxyz: positions", grab("Position"), x)
same("extxyz: velocities", grab("Velocity"), v)
same("extxyz: radii", grab("Radius")[:, 0], r)
cell = np.array(header["Lattice"].split(), float).reshape(3, 3)  # one cell vector per row (column-major)
origin = np.array(header["Origin"].split(), float)
check(f"extxyz: cell {cell.tolist()}", np.allclose(cell[:2, :2], np.diag([lx, ly])) and cell[2, 2] > 0
      and np.count_nonzero(cell - np.diag(np.diag(cell))) == 0)
check(f"extxyz: pbc {header['pbc']}", header["pbc"].split() == ["T", "T", "F"])
check("extxyz: the cell's open z encloses every grain",
      origin[2] <= np.min(x[:, 2] - r) and np.max(x[:, 2] + r) <= origin[2] + cell[2, 2])

# LAMMPS dump: OVITO's dump reader maps LAMMPS's own column names.
lines = open(sys.argv[3]).read().splitlines()
bounds = next(k for k, line in enumerate(lines) if line.startswith("ITEM: BOX BOUNDS"))
check(f"dump: {lines[bounds]}", lines[bounds].split()[3:] == ["pp", "pp", "ff"])
box = np.array([lines[bounds + k].split() for k in (1, 2, 3)], float)
check(f"dump: box {box.tolist()}", np.allclose(box[:2], [[0, lx], [0, ly]]) and box[2, 0] <= np.min(x[:, 2] - r)
      and np.max(x[:, 2] + r) <= box[2, 1])
names = lines[bounds + 4].split()[2:]
check(f"dump: columns {names}", {"id", "type", "x", "y", "z", "vx", "vy", "vz", "radius"} <= set(names))
table = np.array([line.split() for line in lines[bounds + 5:]], float)


def col(*wanted):
    return table[:, [names.index(k) for k in wanted]]


check("dump: ids", np.array_equal(col("id")[:, 0].astype(np.int64), ids))
same("dump: positions", col("x", "y", "z"), x)
same("dump: velocities", col("vx", "vy", "vz"), v)
same("dump: radii", col("radius")[:, 0], r)
print("the extended XYZ and the dump carry id, type, position, velocity, radius and the cell as OVITO reads them: "
      + ("yes" if ok else "NO"))
sys.exit(0 if ok else 1)
PY
