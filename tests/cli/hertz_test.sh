#!/usr/bin/env bash
# booming hertz: its JSON against the paper's equations evaluated here independently (glass, d = 200 um,
# nL = 500: K = 2.34e4 m^(2/3), kn d/mg = 5.4e7, overlap 2.76 nm; the sphere-sphere prefactor 2^(-1/3)
# of K), the plot is a PNG of the asked size, and bad input exits 2.
set -euo pipefail
booming=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$booming" hertz --diameter 200e-6 --layers 500 --json > "$work/h.json"
"$booming" hertz --plot "$work/fig4.png" > /dev/null
/usr/bin/python3 - "$work/h.json" "$work/fig4.png" <<'PY'
import json, math, struct, sys
h = json.load(open(sys.argv[1]))
E, nu, rho, g, d, nL = 50e9, 0.2, 2.4e3, 10.0, 200e-6, 500.0
K = 1.5 * (2 * math.sqrt(2) * E / (math.pi * (1 - nu * nu) * rho * g)) ** (2 / 3)
kn = K * nL ** (1 / 3) / d ** (2 / 3)
delta = 3 * d ** (5 / 3) * nL ** (2 / 3) / (2 * K)
p, s = h["paper"], h["sphere_sphere"]
checks = [("K", p["K"], K), ("kn d/mg", p["kn_star"], kn), ("overlap", p["overlap_m"], delta),
          ("K sphere-sphere", s["K"], K * 2 ** (-1 / 3)), ("sqrt(g/d) Hz", h["sqrt_g_over_d_hz"], math.sqrt(g / d)),
          ("chain Hz", p["chain_hz"], math.sqrt(kn) / (4 * nL) * math.sqrt(g / d))]
ok = True
for name, got, want in checks:
    good = abs(got - want) <= 1e-4 * abs(want)
    ok = ok and good
    print(f"hertz {name}: {got:.5g} (equations {want:.5g}) {'ok' if good else 'FAILED'}")
ok = ok and round(p["K"], -2) == 23400 and round(p["kn_star"] / 1e7, 1) == 5.4 and round(p["overlap_m"] * 1e9, 2) == 2.76
png = open(sys.argv[2], "rb").read()
w, hh = struct.unpack(">II", png[16:24])
print(f"plot: PNG {w}x{hh}")
ok = ok and png[:8] == b"\x89PNG\r\n\x1a\n" and (w, hh) == (960, 640)
sys.exit(0 if ok else 1)
PY
set +e
"$booming" hertz --diameter -1 > "$work/bad.log" 2>&1
code=$?
set -e
[ "$code" = 2 ] && grep -q "diameter" "$work/bad.log" || { cat "$work/bad.log"; echo "FAILED: bad input exit $code"; exit 1; }
echo "hertz: ok"
