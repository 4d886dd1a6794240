#!/usr/bin/env bash
# Issue 19's fifth goal: a bed of 128,000 grains (H/d ~ 640 on the paper's 20 d x 10 d base) through the whole
# protocol, its memory beyond the binary's own. The protocol in short stages (pour 1, tilt 0.5, ramp 0.5, run 0.5
# sqrt(d/g); frames every 0.1, checkpoints every 0.25, the energy ledger and the watchdog on, as a user runs it) at
# 32,000 and 128,000 grains; the marginal memory is the difference of the two peak RSS over the 96,000 grains between
# them. Also prints the cost `booming run` states before it starts, and what the short run measured. Run it alone
# for the times; the memory does not depend on the machine's load.
#   bench/protocol_memory.sh [SCENE] [KN]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
scene=${1:-silbert-oscillation}
kn=${2:-2e5}
booming=${BOOMING:-$root/build/booming}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
declare -A peak
for n in 32000 128000; do
  /usr/bin/time -o "$work/time.$n" -f "%M %e" "$booming" run "$scene" --set grains.count=$n --set contact.kn=$kn --set pour.kn=$kn \
    --set pour.time=1 --set tilt.time=0.5 --set ramp.time=0.5 --set run.time=0.5 --set output.frame_interval=0.1 \
    --set output.checkpoint_interval=0.25 -o "$work/n$n" > "$work/log.$n" 2>&1 || { cat "$work/log.$n" >&2; exit 1; }
  read -r kb seconds < "$work/time.$n"
  peak[$n]=$kb
  echo "N = $n: peak RSS $((kb / 1024)) MiB, $seconds s"
  grep -m1 -i "cost\|estimat" "$work/log.$n" | tr '\r' '\n' | head -1 || true
done
awk -v a="${peak[32000]}" -v b="${peak[128000]}" \
  'BEGIN { printf "marginal memory per grain (peak RSS, 128000 vs 32000 grains, the whole protocol): %.0f bytes\n", (b - a) * 1024 / 96000 }'
