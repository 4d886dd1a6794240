#!/usr/bin/env bash
# Engine against LAMMPS (Debian's lammps: GRANULAR, Open MPI) on the same work in one run: data.chute,
# 3000 steps. Prints atom-steps/s of both on 1 and 2 cores at each neighbour skin of SKINS (default 0.1, the
# benchmark's own, and 0.25, booming's default), the ratios of each code's best against the other's on the
# same cores (LAMMPS's best of ranks and skins), our 1 -> 2 thread scaling, and the marginal memory per grain of an engine-only run
# ((RSS at 128,000 grains - RSS at 32,000) / 96,000; data.chute tiled 2 x 2).
# Run it alone on the machine: a second process on one core halves any timing.
# BEFORE=path/to/an/older/chute_bench adds that build to the same interleaved runs (an A/B of a change, e.g.
# the contact laws' evaluators: build the older commit's chute_bench in a worktree, then BEFORE=... this script).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
steps=${STEPS:-3000}
repeats=${REPEATS:-3}
skins=${SKINS:-0.1 0.25}
"$root/scripts/setup"
"$root/scripts/build" >/dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
zcat "$root/tests/data/lammps-chute/data.chute.gz" > "$work/data.chute"
bench="$root/build/bench/chute_bench"

best() { sort -g | tail -1; }
field() { sed -n "s/.*$1=\([^ ]*\).*/\1/p"; }

lammps_rate() {  # ranks skin
  local ranks=$1 skin=$2 loop
  local out
  out=$(cd "$work" && mpirun --allow-run-as-root --oversubscribe -np "$ranks" lmp -in "$root/bench/in.chute.lmp" \
    -var data "$work/data.chute" -var steps "$steps" -var law hooke -var skin "$skin" -log none -echo none 2>/dev/null)
  loop=$(sed -n 's/^Loop time of \([0-9.e+-]*\) on.*/\1/p' <<<"$out")
  awk -v t="$loop" -v s="$steps" 'BEGIN { printf "%.5e\n", 32000 * s / t }'
}

ours_rate() {  # threads skin
  BOOMING_SKIN=$2 "$bench" "$work/data.chute" "$steps" "$1" | field atom_steps_per_s
}

# Interleaved (LAMMPS, booming, LAMMPS, ...) so that slow phases of a shared machine hit both alike.
declare -A L O B LS OS
before=${BEFORE:-}
for r in 1 2; do
  lam=() our=() old=()
  for k in $(seq "$repeats"); do
    for skin in $skins; do
      lam+=("$(lammps_rate "$r" "$skin") $skin")
      our+=("$(ours_rate "$r" "$skin") $skin")
      if [[ -n "$before" ]]; then
        old+=("$(BOOMING_SKIN=$skin "$before" "$work/data.chute" "$steps" "$r" | field atom_steps_per_s) $skin")
      fi
    done
  done
  for skin in $skins; do
    LS[$r,$skin]=$(printf '%s\n' "${lam[@]}" | awk -v s="$skin" '$2 == s { print $1 }' | best)
    OS[$r,$skin]=$(printf '%s\n' "${our[@]}" | awk -v s="$skin" '$2 == s { print $1 }' | best)
  done
  L[$r]=$(printf '%s\n' "${lam[@]}" | cut -d' ' -f1 | best)
  O[$r]=$(printf '%s\n' "${our[@]}" | cut -d' ' -f1 | best)
  if [[ -n "$before" ]]; then B[$r]=$(printf '%s\n' "${old[@]}" | cut -d' ' -f1 | best); fi
done
l_best_2=$(printf '%s\n%s\n' "${L[1]}" "${L[2]}" | best)

# Memory at booming's default skin (0.25: a longer list than at 0.1).
rss_small=$(BOOMING_SKIN=0.25 "$bench" "$work/data.chute" 200 1 1 | field rss_bytes)
rss_large=$(BOOMING_SKIN=0.25 "$bench" "$work/data.chute" 200 1 2 | field rss_bytes)
hwm_small=$(BOOMING_SKIN=0.25 "$bench" "$work/data.chute" 200 1 1 | field hwm_bytes)
hwm_large=$(BOOMING_SKIN=0.25 "$bench" "$work/data.chute" 200 1 2 | field hwm_bytes)

printf '\nworkload: data.chute (32000 grains), %s steps, best of %s interleaved runs each\n' "$steps" "$repeats"
printf '%-34s %14s\n' "run" "atom-steps/s"
for skin in $skins; do
  printf '%-34s %14s\n' "LAMMPS, 1 MPI rank, skin $skin" "${LS[1,$skin]}"
  printf '%-34s %14s\n' "LAMMPS, 2 MPI ranks, skin $skin" "${LS[2,$skin]}"
  printf '%-34s %14s\n' "booming, 1 thread, skin $skin" "${OS[1,$skin]}"
  printf '%-34s %14s\n' "booming, 2 threads, skin $skin" "${OS[2,$skin]}"
done
if [[ -n "$before" ]]; then
  printf '%-28s %14s\n' "before ($before), 1 thread" "${B[1]}"
  printf '%-28s %14s\n' "before, 2 threads" "${B[2]}"
  awk -v o1="${O[1]}" -v o2="${O[2]}" -v b1="${B[1]}" -v b2="${B[2]}" \
    'BEGIN { printf "this build / before: %.3f (1 thread), %.3f (2 threads)\n", o1 / b1, o2 / b2 }'
fi
awk -v o1="${O[1]}" -v o2="${O[2]}" -v l1="${L[1]}" -v l2="$l_best_2" \
  'BEGIN { printf "ratio on 1 core  (best of skins, booming 1 thread / LAMMPS 1 rank):        %.2fx\n", o1 / l1;
           printf "ratio on 2 cores (best of skins, booming 2 threads / LAMMPS best of 1, 2):  %.2fx\n", o2 / l2;
           printf "booming 1 -> 2 thread scaling:                                            %.2fx\n", o2 / o1 }'
awk -v a="$rss_small" -v b="$rss_large" -v c="$hwm_small" -v d="$hwm_large" \
  'BEGIN { printf "marginal memory per grain (RSS, 128000 vs 32000 grains):   %.0f bytes\n", (b - a) / 96000;
           printf "marginal memory per grain (peak RSS):                       %.0f bytes\n", (d - c) / 96000 }'
