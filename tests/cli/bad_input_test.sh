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

# Bad scenes: each names the file, the line and the key; exit code 2; nothing written.
printf '[contact]\nkn = 2e5\nmu = = 3\n' > "$work/malformed.toml"
expect 2 "malformed.toml:3: malformed TOML" -- "$booming" run "$work/malformed.toml" -o "$work/out"
printf '[contact]\nrestitutoin = 0.9\n' > "$work/unknown.toml"
expect 2 "unknown.toml:2: unknown key 'contact.restitutoin'; did you mean 'contact.restitution'" -- \
  "$booming" run "$work/unknown.toml" -o "$work/out"
printf '[grains]\ncount = "many"\n' > "$work/type.toml"
expect 2 "type.toml:2: grains.count must be an integer" -- "$booming" run "$work/type.toml" -o "$work/out"
printf '# comment\n[contact]\nrestitution = 1.5\n' > "$work/range.toml"
expect 2 "range.toml:3: contact.restitution = 1.5 is out of range" -- "$booming" run "$work/range.toml" -o "$work/out"
expect 2 "integration.tc_over_dt = 4 is out of range" -- "$booming" run --set integration.tc_over_dt=4 -o "$work/out"
expect 2 "did you mean 'contact.kn'" -- "$booming" run --set contact.kk=1 -o "$work/out"
expect 2 "no such scene file or shipped scene" -- "$booming" run no-such-scene -o "$work/out"
# The study's dry run says what would run and writes nothing.
"$booming" reproduce --dry-run -o "$work/full" | grep -q "next: repose/kn20000-n8000/theta18.50 eq-00" \
  || { echo "FAILED: reproduce --dry-run did not list the first repose trial"; fail=1; }
[ ! -e "$work/full" ] || { echo "FAILED: reproduce --dry-run wrote $work/full"; fail=1; }
expect 2 "run.repose_angle is not set" -- "$booming" run --set 'run.theta="repose + 1"' -o "$work/out"
[ ! -e "$work/out" ] || { echo "FAILED: a refused scene wrote $work/out"; fail=1; }
expect 2 "unknown key" -- "$booming" scene "$work/unknown.toml"

# A finished result is not overwritten without --force; a missing checkpoint is named.
mkdir -p "$work/done" && echo '{}' > "$work/done/summary.json"
expect 2 "already holds a result" -- "$booming" run teaching-demo -o "$work/done"
[ "$(cat "$work/done/summary.json")" = '{}' ] || { echo "FAILED: summary.json was clobbered"; fail=1; }
expect 2 "holds no state.h5" -- "$booming" run --resume "$work/empty-folder"
expect 2 "no such state file" -- "$booming" export "$work/empty-folder" --format extxyz

# The explorer: nothing to show, a bad size, no display for a window, a preset in conflict with tc_over_dt.
if "$booming" explore --help > /dev/null 2>&1; then
  expect 2 "needs --serve PORT" -- "$booming" explore --headless -o "$work/explore"
  expect 2 "even and at least 160x120" -- "$booming" explore --serve 0 --size 961x540 -o "$work/explore"
  expect 2 "no display for a window" -- env -u DISPLAY -u WAYLAND_DISPLAY "$booming" explore -o "$work/explore"
fi
expect 2 "is set by integration.accuracy" -- "$booming" --accuracy draft run --set integration.tc_over_dt=30 -o "$work/out"

if [ $fail -eq 0 ]; then echo "bad input: all cases give their message and exit code 2"; fi
exit $fail
