#!/usr/bin/env bash
# cmake --install: the installed booming finds its assets under the prefix (share/booming), not in the source
# tree, and runs the main job (run, analyse, render with its soundtrack, sonify: the tone carried to a real
# bed) from an unrelated folder.
set -euo pipefail
cmake=$1
build=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
"$cmake" --install "$build" --prefix "$prefix" > "$work/install.log" || { cat "$work/install.log"; echo "FAILED: install"; exit 1; }
booming=$prefix/bin/booming
fail=0
[ -x "$booming" ] || { echo "FAILED: no $booming"; exit 1; }
for f in scenes/teaching-demo.toml reproduce/n8000.h5 demos/tilt-demo.toml; do
  [ -f "$prefix/share/booming/$f" ] || { echo "FAILED: share/booming/$f was not installed"; fail=1; }
done
mkdir "$work/elsewhere"
cd "$work/elsewhere"
# The shipped scenes are the installed ones: a scene added there is listed.
cp "$prefix/share/booming/scenes/teaching-demo.toml" "$prefix/share/booming/scenes/installed-only.toml"
"$booming" scene --list > list.txt
grep -qx teaching-demo list.txt && grep -qx installed-only list.txt ||
  { echo "FAILED: the installed binary does not list the installed scenes: $(tr '\n' ' ' < list.txt)"; fail=1; }
# A small bed at the preparation's stiffness (no kn ramp to wait for): the job, not the physics, is under test.
"$booming" run teaching-demo --set grains.count=600 --set box.lx=8 --set box.ly=8 --set pour.time=4 --set contact.kn=2e4 \
  --set tilt.time=2 --set ramp.time=1 --set run.time=1 --set output.frame_interval=0.05 -o run > run.log 2>&1 ||
  { tail -5 run.log; echo "FAILED: run"; exit 1; }
"$booming" analyse run > analyse.log 2>&1 || { tail -5 analyse.log; echo "FAILED: analyse"; exit 1; }
"$booming" render run --size 320x180 --audio > render.log 2>&1 || { tail -5 render.log; echo "FAILED: render"; exit 1; }
"$booming" sonify run --mode extrapolate --duration 1 > sonify.log 2>&1 || { tail -5 sonify.log; echo "FAILED: sonify"; exit 1; }
for f in summary.json series.h5 state.h5 trajectory.h5 analysis.json video.mp4 video.json sound-extrapolate.wav sound-extrapolate.json; do
  [ -s "run/$f" ] || { echo "FAILED: the installed main job wrote no run/$f"; fail=1; }
done
[ $fail -eq 0 ] && echo "installed to $prefix: bin/booming and share/booming; the main job ran from another folder"
exit $fail
