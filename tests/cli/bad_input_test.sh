#!/usr/bin/env bash
# Bad input to the command line gives a message naming the problem and the fix, exit code 2, no crash,
# and nothing clobbered.
set -u
booming=$1
data=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0

expect() {  # expect CODE PATTERN -- command...
  local code=$1 pattern=$2
  shift 3
  local out
  out=$("$@" 2>&1)
  local got=$?
  if [ "$got" -ne "$code" ] || ! grep -q -- "$pattern" <<<"$out"; then
    echo "FAILED: $* -> exit $got (wanted $code), output: $out"
    fail=1
  fi
}

printf 'title\n\n3 atoms\n0 10 xlo xhi\n0 10 ylo yhi\n0 5 zlo zhi\n\nAtoms\n\n1 1 1 1 1 1 1\n' > "$work/truncated.data"
expect 2 "truncated" -- "$booming" run-data "$work/truncated.data" --steps 1
expect 2 "cannot open" -- "$booming" run-data "$work/missing.data" --steps 1
expect 2 "kn = -5 must be positive" -- "$booming" run-data "$data/lammps-chute/data.chute.gz" --steps 1 --kn -5
expect 2 "outside (0, 1]" -- "$booming" run --restitution 1.5 -o "$work/r1"
expect 2 "too coarse" -- "$booming" run --tc-over-dt 4 -o "$work/r2"
# A finished result is not overwritten without --force.
mkdir -p "$work/done" && echo '{}' > "$work/done/summary.json"
expect 2 "already holds a result" -- "$booming" run --time 0.01 -o "$work/done"
[ "$(cat "$work/done/summary.json")" = '{}' ] || { echo "FAILED: summary.json was clobbered"; fail=1; }

if [ $fail -eq 0 ]; then echo "bad input: all cases give their message and exit code 2"; fi
exit $fail
