#!/usr/bin/env bash
# Rendering as a user runs it (issue 19's third goal): the whole `booming render DIR --no-panel` command on a
# 60-frame trajectory of data.chute (32,000 grains, a frame every 10 steps), 1280x720, reading the frames,
# the colour envelope, drawing and H.264 included; against LAMMPS drawing the same 60 states with `dump image`
# (1280x720, PPM, the view of bench/render_vs_lammps.sh) while it runs them, its run without the dump
# subtracted. Both codes step the same LAMMPS-exact states. Best of REPS for each (interleaved). Run it alone.
#   bench/render_command_vs_lammps.sh [REPS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
reps=${1:-3}
booming=${BOOMING:-$root/build/booming}  # the binary whose render is timed (the trajectory: this build)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
zcat "$root/tests/data/lammps-chute/data.chute.gz" > "$work/chute.data"
"$root/build/booming" run lammps-chute --set run.steps=600 --set output.frame_interval=0.001 --set output.sample_interval=0.001 \
  -o "$work/chute" > /dev/null 2>&1
# The benchmark's input with a dump image every 10 steps (or none), 600 steps.
sed -e 's/^run .*//' "$root/bench/in.chute.lmp" > "$work/in.lmp"
cat >> "$work/in.lmp" <<'IN'
if "${image} == 1" then "dump pic all image 10 ${out}/img.*.ppm vz diameter size 1280 720 view 80 -30 zoom 1.5" &
  "dump_modify pic amap -0.05 0.05 ca 0.0 3 min blue 0.0 white max red"
run 599
IN
lammps() {  # lammps IMAGE: wall seconds of the whole run
  mkdir -p "$work/lmp"
  /usr/bin/time -o "$work/t" -f "%e" lmp -in "$work/in.lmp" -var data "$work/chute.data" -var law hooke \
    -var image "$1" -var out "$work/lmp" -log none -echo none > /dev/null 2>&1
  cat "$work/t"
}
best() { sort -g | head -1; }
plain=() images=() ours=()
for rep in $(seq "$reps"); do
  plain+=("$(lammps 0)")
  images+=("$(lammps 1)")
  /usr/bin/time -o "$work/t" -f "%e" "$booming" render "$work/chute" --no-panel --force -o "$work/v.mp4" > /dev/null 2>&1
  ours+=("$(cat "$work/t")")
done
frames=$(ls "$work"/lmp/img.*.ppm | wc -l)
p=$(printf "%s\n" "${plain[@]}" | best)
i=$(printf "%s\n" "${images[@]}" | best)
o=$(printf "%s\n" "${ours[@]}" | best)
python3 - "$p" "$i" "$o" "$frames" <<'PY'
import sys
plain, images, ours, frames = map(float, sys.argv[1:])
lammps = frames / (images - plain)
booming = 60 / ours
print(f"LAMMPS run alone {plain:.2f} s, with dump image {images:.2f} s: {int(frames)} frames, {lammps:.2f} frames/s")
print(f"booming render DIR --no-panel (whole command): {ours:.2f} s for 60 frames, {booming:.2f} frames/s")
print(f"ratio: {booming / lammps:.2f}x")
PY
