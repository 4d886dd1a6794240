#!/usr/bin/env bash
# Long-run agreement with LAMMPS (issue 8): from LAMMPS's chute benchmark state (data.chute, 32000 grains,
# theta = 26, kn = 2e5, gamma_n = 50, mu = 0.5, dt = 1e-4), both codes run STEPS steps (default 1e5 = 10
# sqrt(d/g)) in ensembles of MEMBERS (default 3; each member's mobile grains displaced by a random JITTER d, default
# 1e-6, its own seed), and the mean kinetic energy per mobile grain and the downslope velocity profile over depth (1 d
# bins), averaged over the run, are compared within the ensembles' standard errors. About 11 minutes on 2
# cores (LAMMPS on 2 MPI ranks). Run it alone. Results: docs/lammps-agreement.md.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
booming=${BOOMING:-$here/build/booming}
steps=${STEPS:-100000}
members=${MEMBERS:-3}
jitter=${JITTER:-1e-6}  # d: each member's mobile grains displaced by a random [-j, j]^3
work=${WORK:-$(mktemp -d)}
mkdir -p "$work"
zcat "$here/tests/data/lammps-chute/data.chute.gz" > "$work/data.chute"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
for s in $(seq 1 "$members"); do
  mkdir -p "$work/lammps-$s"
  if [ ! -s "$work/lammps-$s/profile.txt" ]; then
    echo "LAMMPS member $s of $members ($steps steps, 2 ranks)"
    ( cd "$work/lammps-$s" && mpirun -np 2 lmp -in "$here/bench/in.long.lmp" -var data "$work/data.chute" -var seed "$((1000 + s))" \
        -var steps "$steps" -var jitter "$jitter" -var out "$work/lammps-$s" -log "$work/lammps-$s/log.lammps" > /dev/null )
  fi
  if [ ! -s "$work/booming-$s/summary.json" ]; then
    echo "booming member $s of $members ($steps steps, 2 threads)"
    "$booming" run lammps-chute --set run.steps="$steps" --set start.jitter="$jitter" --set scene.seed="$s" \
      --set integration.energy_audit=off --set output.checkpoint_interval=1000 -o "$work/booming-$s" --force > /dev/null 2>&1
  fi
done
/usr/bin/python3 "$here/bench/compare_long_run.py" "$work" "$members"
