#!/usr/bin/env bash
# Engine against LAMMPS (Debian's lammps: GRANULAR, Open MPI) on the same work in one run: data.chute,
# 3000 steps. Prints atom-steps/s of both on 1 and 2 cores, the ratios against LAMMPS's best configuration
# on the same cores, our 1 -> 2 thread scaling, and the marginal memory per grain of an engine-only run
# ((RSS at 128,000 grains - RSS at 32,000) / 96,000; data.chute tiled 2 x 2).
# Run it alone on the machine: a second process on one core halves any timing.
# BEFORE=path/to/an/older/chute_bench adds that build to the same interleaved runs (an A/B of a change, e.g.
# the contact laws' evaluators: build the older commit's chute_bench in a worktree, then BEFORE=... this script).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
steps=${STEPS:-3000}
repeats=${REPEATS:-3}
"$root/scripts/setup"
"$root/scripts/build" >/dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
zcat "$root/tests/data/lammps-chute/data.chute.gz" > "$work/data.chute"
bench="$root/build/bench/chute_bench"

best() { sort -g | tail -1; }
field() { sed -n "s/.*$1=\([^ ]*\).*/\1/p"; }

lammps_rate() {  # ranks
  local ranks=$1 loop
  local out
  out=$(cd "$work" && mpirun --allow-run-as-root --oversubscribe -np "$ranks" lmp -in "$root/bench/in.chute.lmp" \
    -var data "$work/data.chute" -var steps "$steps" -var law hooke -log none -echo none 2>/dev/null)
  loop=$(sed -n 's/^Loop time of \([0-9.e+-]*\) on.*/\1/p' <<<"$out")
  awk -v t="$loop" -v s="$steps" 'BEGIN { printf "%.5e\n", 32000 * s / t }'
}

ours_rate() {  # threads
  "$bench" "$work/data.chute" "$steps" "$1" | field atom_steps_per_s
}

# Interleaved (LAMMPS, booming, LAMMPS, ...) so that slow phases of a shared machine hit both alike.
declare -A L O B
before=${BEFORE:-}
for r in 1 2; do
  lam=() our=() old=()
  for k in $(seq "$repeats"); do
    lam+=("$(lammps_rate "$r")")
    our+=("$(ours_rate "$r")")
    if [[ -n "$before" ]]; then old+=("$("$before" "$work/data.chute" "$steps" "$r" | field atom_steps_per_s)"); fi
  done
  L[$r]=$(printf '%s\n' "${lam[@]}" | best)
  O[$r]=$(printf '%s\n' "${our[@]}" | best)
  if [[ -n "$before" ]]; then B[$r]=$(printf '%s\n' "${old[@]}" | best); fi
done
l_best_2=$(printf '%s\n%s\n' "${L[1]}" "${L[2]}" | best)

rss_small=$("$bench" "$work/data.chute" 200 1 1 | field rss_bytes)
rss_large=$("$bench" "$work/data.chute" 200 1 2 | field rss_bytes)
hwm_small=$("$bench" "$work/data.chute" 200 1 1 | field hwm_bytes)
hwm_large=$("$bench" "$work/data.chute" 200 1 2 | field hwm_bytes)

printf '\nworkload: data.chute (32000 grains), %s steps, best of %s interleaved runs each\n' "$steps" "$repeats"
printf '%-28s %14s\n' "run" "atom-steps/s"
printf '%-28s %14s\n' "LAMMPS, 1 MPI rank" "${L[1]}"
printf '%-28s %14s\n' "LAMMPS, 2 MPI ranks" "${L[2]}"
printf '%-28s %14s\n' "booming, 1 thread" "${O[1]}"
printf '%-28s %14s\n' "booming, 2 threads" "${O[2]}"
if [[ -n "$before" ]]; then
  printf '%-28s %14s\n' "before ($before), 1 thread" "${B[1]}"
  printf '%-28s %14s\n' "before, 2 threads" "${B[2]}"
  awk -v o1="${O[1]}" -v o2="${O[2]}" -v b1="${B[1]}" -v b2="${B[2]}" \
    'BEGIN { printf "this build / before: %.3f (1 thread), %.3f (2 threads)\n", o1 / b1, o2 / b2 }'
fi
awk -v o1="${O[1]}" -v o2="${O[2]}" -v l1="${L[1]}" -v l2="$l_best_2" \
  'BEGIN { printf "ratio on 1 core  (booming 1 thread / LAMMPS 1 rank):        %.2fx\n", o1 / l1;
           printf "ratio on 2 cores (booming 2 threads / LAMMPS best of 1, 2):  %.2fx\n", o2 / l2;
           printf "booming 1 -> 2 thread scaling:                              %.2fx\n", o2 / o1 }'
awk -v a="$rss_small" -v b="$rss_large" -v c="$hwm_small" -v d="$hwm_large" \
  'BEGIN { printf "marginal memory per grain (RSS, 128000 vs 32000 grains):   %.0f bytes\n", (b - a) / 96000;
           printf "marginal memory per grain (peak RSS):                       %.0f bytes\n", (d - c) / 96000 }'
