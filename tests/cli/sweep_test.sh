#!/usr/bin/env bash
# booming sweep end to end on a tiny bed (3 stiffnesses x 2 seeds, resting after the protocol): one table
# row per run with a frequency, a fitted exponent of f_v against kn near the chain model's 1/2 (within
# 0.1), a rerun that skips every done point, the same table from `mpirun -n 2` (the study's segment runner
# over MPI: rank 0 schedules, rank 1 runs, one engine thread), and a scene without [sweep] refused with exit 2.
set -euo pipefail
booming=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/tiny.toml" <<'TOML'
[scene]
name = "tiny-sweep"
[grains]
count = 500
[box]
lx = 8
ly = 8
[pour]
time = 4
kn = 2e4
[tilt]
time = 2
[run]
theta = 0
time = 4
[sweep]
key = "contact.kn"
values = [2e4, 8e4, 3.2e5]
seeds = [1, 2]
TOML
"$booming" sweep "$work/tiny.toml" -o "$work/serial" > "$work/serial.log" 2>&1 || { cat "$work/serial.log"; exit 1; }
/usr/bin/python3 - "$work/serial" <<'PY'
import csv, json, math, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/sweep.csv")))
fits = {f["name"]: f for f in json.load(open(sys.argv[1] + "/fits.json"))["fits"]}
f = fits["f_v against contact.kn"]
ok = len(rows) == 6 and all(float(r["ok"]) == 1 and float(r["f_v"]) > 0 for r in rows) and abs(f["exponent"] - 0.5) < 0.1
print(f"sweep: {len(rows)} rows, f_v ~ kn^({f['exponent']:.3f} +- {f['exponent_error']:.3f}): " + ("ok" if ok else "FAILED"))
sys.exit(0 if ok else 1)
PY
start=$(date +%s.%N)
"$booming" sweep "$work/tiny.toml" -o "$work/serial" > "$work/again.log" 2>&1
[ "$(grep -c skipped "$work/again.log")" = 6 ] || { cat "$work/again.log"; echo "FAILED: the rerun did not skip the 6 done points"; exit 1; }
echo "rerun: 6 of 6 points skipped in $(python3 -c "import time; print(f'{time.time() - $start:.1f}')") s"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
mpirun -n 2 "$booming" sweep "$work/tiny.toml" -o "$work/mpi" > "$work/mpi.log" 2>&1 || { cat "$work/mpi.log"; exit 1; }
grep -q "on rank 1" "$work/mpi.log" || { echo "FAILED: no point ran on rank 1"; exit 1; }
# The same results whatever the ranks and threads (the engine is bit-identical across thread counts); the
# wall-time column differs.
diff <(cut -d, -f1-18 "$work/serial/sweep.csv") <(cut -d, -f1-18 "$work/mpi/sweep.csv") ||
  { echo "FAILED: mpirun -n 2 gave another table"; exit 1; }
echo "mpirun -n 2: the same table"
set +e
"$booming" sweep teaching-demo -o "$work/none" > "$work/none.log" 2>&1
code=$?
set -e
[ "$code" = 2 ] && grep -q "no \[sweep\]" "$work/none.log" || { cat "$work/none.log"; echo "FAILED: exit $code"; exit 1; }
echo "sweep: ok"
