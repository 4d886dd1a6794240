#!/usr/bin/env bash
# A run's trajectory.h5 and state.h5 open in MDAnalysis (Debian's python3-mdanalysis, its H5MDReader) with the
# positions, velocities and box (lx, ly, the placeholder height, right angles) that h5py reads from them, frame by
# frame, at the same times; MDAnalysis finds no units it knows (it refuses to convert, and loads with
# convert_units=False), while every dataset states its reduced unit in reduced_unit and /parameters the system.
set -euo pipefail
booming=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
py=/usr/bin/python3
if ! "$py" -c 'import MDAnalysis' 2>/dev/null; then
  echo "MDAnalysis (Debian package python3-mdanalysis) is missing: run scripts/setup"
  exit 1
fi

# A second of falling grains and half a second of run (the files, not the physics, are under test).
"$booming" run teaching-demo --set grains.count=200 --set box.lx=5 --set box.ly=5 --set pour.time=1 --set tilt.time=0 \
  --set contact.kn=2e4 --set pour.kn=2e4 --set ramp.time=0 --set run.time=0.5 --set output.frame_interval=0.1 \
  --set integration.threads=1 -o "$work/run" > "$work/run.log" 2>&1 || { cat "$work/run.log"; exit 1; }

# Debian's MDAnalysis warns on stderr about a module Python 3.11 deprecates: stderr is shown only on failure.
"$py" - "$work/run" 2> "$work/python.log" <<'PY' || { cat "$work/python.log"; exit 1; }
import sys
import h5py
import MDAnalysis as mda
import numpy as np

run = sys.argv[1]
ok = True


def check(what, good):
    global ok
    ok = ok and bool(good)
    if not good:
        print(f"FAILED: {what}")


for name, least in (("trajectory.h5", 3), ("state.h5", 1)):
    path = f"{run}/{name}"
    with h5py.File(path, "r") as f:
        a = f["particles/all"]
        n = a["position/value"].shape[1]
        # The grains carry no topology: an empty universe of n atoms takes the file as its trajectory.
        u = mda.Universe.empty(n, trajectory=True)
        u.load_new(path, format="H5MD", convert_units=False)
        frames = a["position/value"].shape[0]
        check(f"{name}: MDAnalysis reads {u.trajectory.n_frames} of its {frames} frames (at least {least})",
              u.trajectory.n_frames == frames >= least)
        for k, ts in enumerate(u.trajectory):
            edges = a["box/edges/value"][k]
            check(f"{name} frame {k}: positions", np.array_equal(ts.positions, a["position/value"][k].astype(np.float32)))
            check(f"{name} frame {k}: velocities", np.array_equal(ts.velocities, a["velocity/value"][k].astype(np.float32)))
            check(f"{name} frame {k}: box {ts.dimensions} against edges {edges.tolist()}",
                  ts.dimensions is not None and np.allclose(ts.dimensions, [*np.diag(edges), 90, 90, 90]))
            check(f"{name} frame {k}: time", ts.time == a["position/time"][k])
        check(f"{name}: box edges not lx, ly of the scene", np.allclose(np.diag(a["box/edges/value"][0])[:2], [5, 5]))
        top = float(np.max(a["position/value"][-1][:, 2] + a["radius"][()]))
        check(f"{name}: the open z's placeholder is not twice the top {top}",
              abs(a["box/edges/value"][-1][2, 2] - 2 * top) < 1e-5)
        check(f"{name}: boundary", [b.decode() for b in a["box"].attrs["boundary"]] == ["periodic", "periodic", "none"])
        # The units: none in H5MD's unit attribute, each dataset's own in reduced_unit, the system in /parameters.
        with_unit = []
        f.visititems(lambda key, obj: with_unit.append(key) if "unit" in obj.attrs else None)
        check(f"{name}: unit attributes on {with_unit}", not with_unit)
        check(f"{name}: position's reduced_unit", a["position/value"].attrs["reduced_unit"] == b"d")
        check(f"{name}: velocity's reduced_unit", a["velocity/value"].attrs["reduced_unit"] == b"sqrt(g d)")
        check(f"{name}: time's reduced_unit", a["position/time"].attrs["reduced_unit"] == b"sqrt(d/g)")
        check(f"{name}: /parameters unit_length", f["parameters"].attrs["unit_length"].startswith(b"d "))
        try:
            mda.Universe.empty(n, trajectory=True).load_new(path, format="H5MD")
            check(f"{name}: MDAnalysis converted reduced units", False)
        except ValueError:
            pass
print(f"trajectory.h5 and state.h5 open in MDAnalysis {mda.__version__} with h5py's positions, velocities and box: "
      + ("yes" if ok else "NO"))
sys.exit(0 if ok else 1)
PY
