#!/usr/bin/env bash
# booming render: a small run's trajectory becomes an MP4 that ffprobe (not our decoder) reads with one
# H.264 stream of the right frame count and size and one AAC soundtrack as long as the picture, with its
# JSON sidecar; bad render options exit 2.
set -euo pipefail
booming=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$booming" run teaching-demo --set grains.count=600 --set box.lx=8 --set box.ly=8 --set pour.time=4 \
  --set tilt.time=2 --set run.time=1 --set output.frame_interval=0.05 -o "$work/run" > /dev/null 2>&1
"$booming" render "$work/run" --size 320x180 --camera oblique --audio > /dev/null 2>&1
probe=$(ffprobe -v error -select_streams v -count_frames -show_entries stream=codec_name,width,height,nb_read_frames \
        -of csv=p=0 "$work/run/video.mp4")
echo "ffprobe: $probe"
[ "$probe" = "h264,320,180,20" ] || { echo "FAILED: expected h264,320,180,20"; exit 1; }
audio=$(ffprobe -v error -select_streams a -show_entries stream=codec_name,sample_rate,duration -of csv=p=0 "$work/run/video.mp4")
video=$(ffprobe -v error -select_streams v -show_entries stream=duration -of csv=p=0 "$work/run/video.mp4")
echo "ffprobe audio: $audio; video duration $video"
python3 -c "
import sys
codec, rate, dur = '$audio'.split(',')
ok = codec == 'aac' and rate == '48000' and abs(float(dur) - float('$video')) < 0.05
sys.exit(0 if ok else 1)" || { echo "FAILED: expected one AAC 48 kHz stream as long as the video"; exit 1; }
grep -q '"frames": 20' "$work/run/video.json" || { echo "FAILED: sidecar"; exit 1; }
set +e
"$booming" render "$work/run" > /dev/null 2>&1; code=$?
[ $code -eq 2 ] || { echo "FAILED: overwriting without --force exited $code"; exit 1; }
"$booming" render "$work/run" --camera sideways --force > /dev/null 2>&1; code=$?
[ $code -eq 2 ] || { echo "FAILED: a bad camera exited $code"; exit 1; }
echo "render: video and sidecar ok"
