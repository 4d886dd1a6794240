#!/usr/bin/env bash
# Our offscreen renderer against LAMMPS's `dump image` (write_dump ... image) on the same states at the same
# size, in one run: data.chute (32,000 grains) and a generated 8,200-grain bed, 1280x720, colour by vz,
# LAMMPS with `view 80 -30 zoom 1.5`, PPM output (no PNG compression timed), plain and with `ssao yes`.
# Frames/s of LAMMPS come from the difference of two runs (1 and K frames), so reading the data is not
# counted. Writes docs/render-vs-lammps.png (one frame of each, side by side). Run it alone.
#   bench/render_vs_lammps.sh [FRAMES]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
frames=${1:-20}
"$root/scripts/setup"
"$root/scripts/build" > /dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
bench="$root/build/bench/render_bench"
zcat "$root/tests/data/lammps-chute/data.chute.gz" > "$work/chute.data"
"$bench" --grains 8000 --frames 1 --write-data "$work/bed.data" > /dev/null
cat > "$work/image.lmp" <<'IN'
units lj
atom_style sphere
boundary p p fs
read_data ${data}
variable n loop ${frames}
label again
write_dump all image ${out}.${n}.ppm vz diameter size 1280 720 view 80 -30 zoom 1.5 ssao ${ssao} 4539 0.6 modify amap -0.05 0.05 ca 0.0 3 min blue 0.0 white max red
next n
jump SELF again
IN
lammps_fps() {  # lammps_fps DATA SSAO FRAMES
  local t1 tk
  t1=$( { /usr/bin/time -f "%e" lmp -in "$work/image.lmp" -var data "$1" -var frames 1 -var out "$work/one" -var ssao "$2" -log none -echo none > /dev/null; } 2>&1 | tail -1)
  tk=$( { /usr/bin/time -f "%e" lmp -in "$work/image.lmp" -var data "$1" -var frames "$3" -var out "$work/lmp" -var ssao "$2" -log none -echo none > /dev/null; } 2>&1 | tail -1)
  python3 -c "print(f'{($3 - 1) / ($tk - $t1):.3f}')"
}
printf "%-34s %10s %10s\n" "renderer (1280x720)" "32000" "8200"
for ssao in no yes; do
  k=$frames; [ "$ssao" = yes ] && k=4
  printf "%-34s %10s %10s\n" "LAMMPS dump image, ssao $ssao" "$(lammps_fps "$work/chute.data" $ssao $k)" "$(lammps_fps "$work/bed.data" $ssao $k)"
done
ours32=$("$bench" "$work/chute.data" --frames "$frames" --png "$work/ours.ppm")
ours8=$("$bench" --grains 8000 --frames "$frames")
field() { sed -n "s/.*$1=\([^ ]*\).*/\1/p"; }
printf "%-34s %10s %10s\n" "booming render (draw + read back)" "$(field render_fps <<<"$ours32")" "$(field render_fps <<<"$ours8")"
printf "%-34s %10s %10s\n" "booming render + H.264 encode" "$(field render_encode_fps <<<"$ours32")" "$(field render_encode_fps <<<"$ours8")"
echo "$ours32" | sed -n 's/.*renderer=\(.*\)/our renderer: \1/p'
lmp -in "$work/image.lmp" -var data "$work/chute.data" -var frames 1 -var out "$work/ao" -var ssao yes -log none -echo none > /dev/null
ffmpeg -v error -y -i "$work/ours.ppm" -i "$work/ao.1.ppm" -filter_complex "[0][1]hstack,scale=1280:-2" "$root/docs/render-vs-lammps.png"
echo "wrote docs/render-vs-lammps.png (left: booming, right: LAMMPS with ssao)"
