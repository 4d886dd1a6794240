#!/usr/bin/env bash
# A state goes from this engine to LAMMPS and back: booming writes a data file after 50 steps, LAMMPS
# (Debian's lmp) reads it and reports the same kinetic energy, writes it again with write_data, and booming
# reads LAMMPS's file and reports the same kinetic energy again.
set -euo pipefail
booming=$1
data=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if ! command -v lmp >/dev/null; then echo "lmp (Debian package lammps) is missing: run scripts/setup"; exit 1; fi

ours=$("$booming" --threads 2 run-data "$data/lammps-chute/data.chute.gz" --steps 50 -o "$work/ours.data" 2>/dev/null |
       sed -n 's/^step *50 *ke_translational \([^ ]*\) .*/\1/p')
cat > "$work/in.read" <<IN
units lj
atom_style sphere
boundary p p fs
read_data $work/ours.data
thermo_style custom step atoms ke
thermo_modify norm no
run 0
write_data $work/lammps.data
IN
lammps=$(cd "$work" && lmp -in in.read -log none -echo none 2>&1 | awk '$1 == "0" && $2 == "32000" {print $3}' | head -1)
back=$("$booming" run-data "$work/lammps.data" --steps 0 2>/dev/null | sed -n 's/^step *0 *ke_translational \([^ ]*\) .*/\1/p' | head -1)
echo "kinetic energy: booming $ours, LAMMPS reading booming's file $lammps, booming reading LAMMPS's file $back"
python3 - "$ours" "$lammps" "$back" <<'PY'
import sys
ours, lammps, back = map(float, sys.argv[1:])
ok = abs(lammps - ours) / ours < 1e-7 and abs(back - ours) / ours < 1e-7
print("round trip through LAMMPS: " + ("agrees to 1e-7" if ok else "DISAGREES"))
sys.exit(0 if ok else 1)
PY
