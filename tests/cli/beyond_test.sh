#!/usr/bin/env bash
# Beyond the paper, end to end on a small Hertz bed at rest: the run's chain_frequency is the Hertz chain
# model (checked against an independent numpy eigen-solution of the chain with k_j = 1.5 kn^(2/3) R^(1/3)
# (j mg)^(1/3)), and `sonify --mode extrapolate` carries its mode to glass at d = 200 um, nL = 500 by that
# chain model: the WAV peaks where the sidecar says, and the sidecar's tone is the chain ratio.
set -eu
booming=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$booming" run hertz-depth --set grains.count=300 --set box.lx=6 --set box.ly=6 --set pour.time=6 --set tilt.time=3 \
  --set run.time=6 --set sweep.key= --set sweep.values=[] --set sweep.seeds=[] -o "$work/run" > /dev/null 2>&1
"$booming" analyse "$work/run" > /dev/null
"$booming" sonify "$work/run" --mode extrapolate --layers 500 -o "$work/run/ext.wav" > /dev/null
/usr/bin/python3 - "$work/run" <<'PY'
import json, struct, sys
import numpy as np
run = sys.argv[1]
a = json.load(open(f"{run}/analysis.json"))
side = json.load(open(f"{run}/ext.json"))

def chain(kn, layers):
    n = max(1, int(round(layers)))
    k = 1.5 * kn ** (2 / 3) * 0.25 ** (1 / 3) * np.arange(1, n + 1) ** (1 / 3)  # contact j carries j mg
    K = np.zeros((n, n))
    for i in range(n):
        K[i, i] = k[i] + (k[i - 1] if i > 0 else 0.0)
        if i > 0:
            K[i, i - 1] = K[i - 1, i] = -k[i - 1]
    return np.sqrt(np.linalg.eigvalsh(K).min()) / (2 * np.pi)

ok = True
want_chain = chain(a["kn"], a["layers"])
if abs(a["chain_frequency"] - want_chain) > 1e-4 * want_chain:
    print(f"FAILED: chain_frequency {a['chain_frequency']} against the Hertz chain {want_chain}"); ok = False
glass = 4 * 50e9 / (np.pi * (1 - 0.2 ** 2) * 2400 * 9.81 * 200e-6)  # kn d/mg of glass at d = 200 um
if abs(side["target_kn"] / glass - 1) > 1e-4:
    print(f"FAILED: target kn {side['target_kn']} against glass {glass}"); ok = False
expected = side["measured_frequency"] * chain(glass, 500) / chain(a["kn"], a["layers"]) * side["hz_per_sqrt_g_over_d"]
if abs(side["partials_hz"][0] / expected - 1) > 1e-4:
    print(f"FAILED: extrapolated {side['partials_hz'][0]} Hz against the chain ratio {expected} Hz"); ok = False
raw = open(f"{run}/ext.wav", "rb").read()
at = raw.find(b"data")
x = np.frombuffer(raw[at + 8:at + 8 + struct.unpack("<I", raw[at + 4:at + 8])[0]], "<f4")
X = np.abs(np.fft.rfft(x * np.hanning(len(x)), 8 * len(x)))
got = np.fft.rfftfreq(8 * len(x), 1 / 48000)[np.argmax(X)]
if abs(got - side["partials_hz"][0]) > 0.01 * got:
    print(f"FAILED: the WAV peaks at {got} Hz, the sidecar says {side['partials_hz'][0]}"); ok = False
print(f"Hertz bed nL = {a['layers']:.2f}: f_v {a['refined_frequency']:.3f}, chain {want_chain:.3f}; at nL = 500 in glass "
      f"{side['partials_hz'][0]:.1f} Hz" + ("" if ok else " FAILED"))
sys.exit(0 if ok else 1)
PY
