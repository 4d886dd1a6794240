#!/usr/bin/env bash
# The main job from a fresh clone (issue 19's fourth goal: <= 4 minutes on 2 cores, the build included): the
# repository's committed tree cloned into a temporary folder, configured and built as `scripts/run` builds it
# (Release, the `booming` target only, no compiler cache), then `scripts/run` itself (the job as the user runs
# it; its setup only checks, in under a second, and its build finds nothing to do), each timed. The packages are
# taken as installed. Run it alone: the study paused or stopped, nothing else building.
#   bench/main_job_from_clone.sh [UNITY]    UNITY: ON (default, as shipped) or OFF (file by file, for the A/B)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
unity=${1:-ON}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
git clone -q "$root" "$work/booming"
cd "$work/booming"
export CCACHE_DISABLE=1
now() { date +%s.%N; }
since() { echo "$(now) - $1" | bc; }
lines=()
logOf() { echo "$work/$(echo "$1" | tr -c 'A-Za-z0-9\n' '_').log"; }
timed() {  # timed LABEL COMMAND...: runs it, its output to a log, its wall time kept
  local label=$1 start log
  log=$(logOf "$1")
  shift
  start=$(now)
  "$@" > "$log" 2>&1 || { echo "failed: $label (see below)" >&2; tail -n 20 "$log" >&2; exit 1; }
  lines+=("$(printf '%-34s %7.1f s' "$label" "$(since "$start")")")
}
total=$(now)
timed "configure" cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DBOOMING_UNITY_BUILD="$unity"
timed "build (booming, $(nproc) jobs)" cmake --build build -j "$(nproc)" --target booming
# The job as the user runs it: scripts/run (its setup finds every package, its build has nothing left to do).
timed "scripts/run (the job)" scripts/run
tr '\r' '\n' < "$(logOf "scripts/run (the job)")" | grep -a -E "done in|^wrote" | sed 's/^/    /' || true
echo "main job from a fresh clone of $(git -C "$root" rev-parse --short HEAD), unity build $unity, $(date -u +%F)"
printf '%s\n' "${lines[@]}"
printf '%-34s %7.1f s (goal 240 s)\n' "total" "$(since "$total")"
