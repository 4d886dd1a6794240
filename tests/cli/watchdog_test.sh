#!/usr/bin/env bash
# The watchdog: a run that leaves the model's range stops with exit code 3, a message naming the cause and
# the fix, and the last good state readable in state.h5 (booming export reads it back), the same whether it was kept in
# memory or (a large bed) on disk.
set -u
booming=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
small=(--set grains.count=300 --set box.lx=6 --set box.ly=6 --set pour.time=6 --set tilt.time=0 --set run.time=1)

# Overlaps beyond the limit: the pour's impacts press kn = 2e4 contacts by more than 0.005 d.
out=$("$booming" run "${small[@]}" --set contact.kn=2e4 --set integration.max_overlap=0.005 -o "$work/overlap" 2>&1)
code=$?
if [ "$code" -ne 3 ] || ! grep -q "exceeds integration.max_overlap = 0.005 d" <<<"$out" || ! grep -q "raise contact.kn" <<<"$out" ||
   ! grep -q "The last good state (t = " <<<"$out"; then
  echo "FAILED: overlap watchdog: exit $code, output: $out"
  fail=1
fi
if ! "$booming" export "$work/overlap" --format extxyz -o "$work/overlap/last.extxyz" > /dev/null 2>&1; then
  echo "FAILED: the last good state in $work/overlap/state.h5 is not readable"
  fail=1
fi
[ -e "$work/overlap/summary.json" ] && { echo "FAILED: a stopped run wrote summary.json"; fail=1; }

# A large bed keeps its last good state on disk (last-good.h5), not in memory: the same stop, the same state.
out=$("$booming" run "${small[@]}" --set integration.last_good_in_memory=0 --set contact.kn=2e4 --set integration.max_overlap=0.005 \
  -o "$work/overlap-disk" 2>&1)
code=$?
if [ "$code" -ne 3 ] || ! grep -q "The last good state (t = " <<<"$out" || compgen -G "$work/overlap-disk/last-good*" > /dev/null; then
  echo "FAILED: overlap watchdog with the last good state on disk: exit $code, output: $out"
  fail=1
fi
if ! "$booming" export "$work/overlap-disk" --format extxyz -o "$work/overlap-disk/last.extxyz" > /dev/null 2>&1 ||
   ! cmp -s "$work/overlap/last.extxyz" "$work/overlap-disk/last.extxyz"; then
  echo "FAILED: the last good state kept on disk differs from the one kept in memory"
  fail=1
fi

# A balance that cannot close at the tolerance asked (1e-9 of the energy that flowed).
out=$("$booming" run "${small[@]}" --set integration.balance_tolerance=1e-9 -o "$work/balance" 2>&1)
code=$?
if [ "$code" -ne 3 ] || ! grep -q "the energy balance no longer closes" <<<"$out" || ! grep -q "use integration.tc_over_dt >= " <<<"$out"; then
  echo "FAILED: balance watchdog: exit $code, output: $out"
  fail=1
fi

# The same small run with the defaults closes its balance in every stage (summary.json); one whose last good state
# lived on disk leaves no last-good file behind.
"$booming" run "${small[@]}" -o "$work/ok" > /dev/null 2>&1 || { echo "FAILED: the default run stopped"; fail=1; }
"$booming" run "${small[@]}" --set integration.last_good_in_memory=0 -o "$work/ok-disk" > /dev/null 2>&1 || { echo "FAILED: the default run stopped"; fail=1; }
compgen -G "$work/ok-disk/last-good*" > /dev/null && { echo "FAILED: a finished run left $(ls "$work"/ok-disk/last-good*)"; fail=1; }
if ! /usr/bin/python3 - "$work/ok/summary.json" <<'PY'
import json, sys
stages = json.load(open(sys.argv[1]))["stages"]
bad = [s for s in stages if s["steps"] > 0 and (s["energy_residual"] is None or abs(s["energy_residual"]) > 1e-3)]
sys.exit(1 if bad or not stages else 0)
PY
then
  echo "FAILED: a stage's energy residual is missing or above 1e-3: $(cat "$work/ok/summary.json")"
  fail=1
fi
exit $fail
