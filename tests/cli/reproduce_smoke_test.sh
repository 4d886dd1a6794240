#!/usr/bin/env bash
# booming reproduce --smoke: the study's machinery end to end on beds of a few hundred grains (its numbers
# are not the paper's, and the test asserts none of them): report.md has a verdict for each of the paper's
# 12 statements (the steady-flow stress balance among them), the beyond-the-paper section its 5 (Hertz beds, soft layer), a row per run, the plots are
# PNG files, and a rerun skips every point.
set -euo pipefail
booming=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$booming" reproduce --smoke -o "$work/r" > "$work/log" 2>&1 || { tail -30 "$work/log"; exit 1; }
/usr/bin/python3 - "$work/r" <<'PY'
import os, sys
root = sys.argv[1]
lines = open(root + "/report.md").read().splitlines()
def table(header):
    """The rows of the markdown table under `header` (its header and rule lines skipped)."""
    rows = []
    for line in lines[lines.index(header) + 2:]:
        if not line.startswith("|"):
            break
        rows.append(line)
    return rows


statements = table("| the paper says | we measured | |")
verdicts = [s.rsplit("|", 2)[1].strip() for s in statements]
ok = len(statements) == 12 and all(v in ("agrees", "**disagrees**", "not measured") for v in verdicts)
beyond = table("| statement | we measured | |")
ok = ok and len(beyond) == 5 and all(b.rsplit("|", 2)[1].strip() in ("agrees", "**disagrees**", "not measured", "measured")
                                     for b in beyond)
runs = [l for l in lines if l.startswith("| kn-") or l.startswith("| n-") or l.startswith("| sigma-") or
        l.startswith("| theta-") or l.startswith("| repose-") or l.startswith("| hertz-n-") or l.startswith("| soft-")]
ok = ok and len(runs) == 13
for png in ["frequency_kn.png", "amplitude_kn.png", "frequency_depth.png", "repose.png", "hertz_depth.png", "soft_layer.png"]:
    data = open(os.path.join(root, png), "rb").read(8)
    ok = ok and data == b"\x89PNG\r\n\x1a\n"
print(f"reproduce --smoke: {len(statements)} statements ({verdicts.count('agrees')} agree), {len(beyond)} beyond, {len(runs)} runs, plots: "
      + ("ok" if ok else "FAILED"))
sys.exit(0 if ok else 1)
PY
"$booming" reproduce --smoke -o "$work/r" > "$work/again" 2>&1
[ "$(grep -c skipped "$work/again")" = 13 ] || { cat "$work/again"; echo "FAILED: the rerun did not skip the 13 points"; exit 1; }
echo "rerun: every point skipped"
