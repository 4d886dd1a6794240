#!/usr/bin/env bash
# A run's trajectory.xdmf opens in every XDMF reader that ParaView (pvpython) offers for it, its default
# included (the Xdmf3 readers S and T and the legacy "XDMF Reader"): each loads, at every time of
# trajectory.h5, every grain with the positions, velocities and radii that h5py reads there. Skipped (exit 0,
# "skipped") without pvpython: Debian's paraview and python3-paraview, which scripts/setup --paraview installs.
set -euo pipefail
booming=$1
if ! command -v pvpython >/dev/null; then
  echo "skipped: pvpython is not installed (scripts/setup --paraview installs paraview and python3-paraview)"
  exit 0
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# A second of falling grains and half a second of run (the files, not the physics, are under test).
"$booming" run teaching-demo --set grains.count=200 --set box.lx=5 --set box.ly=5 --set pour.time=1 --set tilt.time=0 \
  --set contact.kn=2e4 --set pour.kn=2e4 --set ramp.time=0 --set run.time=0.5 --set output.frame_interval=0.1 \
  --set integration.threads=1 -o "$work/run" > "$work/run.log" 2>&1 || { cat "$work/run.log"; exit 1; }

cat > "$work/check.py" <<'PY'
import sys
import h5py
import numpy as np
from paraview import servermanager, simple
from vtkmodules.util.numpy_support import vtk_to_numpy

xdmf = sys.argv[1]
with h5py.File(xdmf[: -len(".xdmf")] + ".h5", "r") as f:
    a = f["particles/all"]
    times = a["position/time"][()]
    position, velocity, radius = a["position/value"][()], a["velocity/value"][()], a["radius"][()]

session = servermanager.ActiveConnection.Session
factory = servermanager.vtkSMProxyManager.GetProxyManager().GetReaderFactory()
if factory.GetNumberOfRegisteredPrototypes() == 0:
    factory.UpdateAvailableReaders()
factory.CanReadFile(xdmf, session)
default = factory.GetReaderName()
found = factory.GetPossibleReaders(xdmf, session)
names = [found.GetString(i + 1) for i in range(0, found.GetLength(), 3) if "xdmf" in found.GetString(i + 1).lower()]
ok = default in names and {"XdmfReader", "Xdmf3ReaderS", "Xdmf3ReaderT"} <= set(names)
print(f"ParaView's XDMF readers: {names}, the default {default}")


def points(data):
    """The points and point arrays of a data set or of the first non-empty block of a composite."""
    if data.IsA("vtkCompositeDataSet"):
        it = data.NewIterator()
        it.InitTraversal()
        while not it.IsDoneWithTraversal():
            block = it.GetCurrentDataObject()
            if block.GetNumberOfPoints() > 0:
                return points(block)
            it.GoToNextItem()
        return 0, None, None, None
    n = data.GetNumberOfPoints()
    if n == 0:
        return 0, None, None, None
    pd = data.GetPointData()
    return (n, vtk_to_numpy(data.GetPoints().GetData()), vtk_to_numpy(pd.GetArray("velocity")),
            vtk_to_numpy(pd.GetArray("radius")))


for name in names:
    reader = servermanager._getPyProxy(servermanager.ProxyManager().NewProxy("sources", name))
    prop = servermanager.vtkSMCoreUtilities.GetFileNameProperty(reader.SMProxy)
    setattr(reader, prop, [xdmf] if name == "XdmfReader" else xdmf)
    reader.UpdatePipelineInformation()
    steps = list(reader.TimestepValues or [])
    good = np.allclose(steps, times)
    counts = []
    for k, t in enumerate(times):
        reader.UpdatePipeline(t)
        n, x, v, r = points(servermanager.Fetch(reader))
        counts.append(n)
        good = good and n == len(radius) and np.array_equal(x, position[k]) and np.array_equal(v, velocity[k]) \
            and np.array_equal(r, radius)
    print(f"{name}: {len(steps)} times, points per time {counts}: " + ("ok" if good else "FAILED"))
    ok = ok and good
print("trajectory.xdmf opens in every ParaView XDMF reader with trajectory.h5's grains: " + ("yes" if ok else "NO"))
sys.exit(0 if ok else 1)
PY
# pvpython reports its own warnings on stderr; the check's lines are on stdout.
pvpython "$work/check.py" "$work/run/trajectory.xdmf" 2> "$work/pvpython.log" || { tail -20 "$work/pvpython.log"; exit 1; }
