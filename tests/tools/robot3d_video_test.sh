#!/usr/bin/env bash
# robot3d run --video writes an H.264 MP4 whose frames match the fps and duration;
# without ffmpeg, or with a bad size, it fails with exit 2 before simulating
set -u
bin=$1 fail=0
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$bin/robot3d" run morphologies/caterpillar.urdf --duration 2 --fps 30 --size 320x240 \
  --video "$tmp/cat.mp4" --filmstrip "$tmp/strip.png" --every 1 >"$tmp/out.json" 2>/dev/null \
  || { echo "run --video failed"; fail=1; }
probe=$(ffprobe -v error -select_streams v:0 -count_frames \
  -show_entries stream=codec_name,pix_fmt,width,height,nb_read_frames,r_frame_rate -of csv=p=0 "$tmp/cat.mp4")
[ "$probe" = "h264,320,240,yuv420p,30/1,60" ] || { echo "unexpected video: $probe"; fail=1; }
tail -n 1 "$tmp/out.json" | grep -q '"video_frames":60' || { echo "summary lacks video_frames 60"; fail=1; }
[ -s "$tmp/strip.png" ] || { echo "no filmstrip"; fail=1; }
# wall_time includes all rendering: render_time is a part of it
/usr/bin/python3 -c "
import json, sys
s = json.loads(open('$tmp/out.json').read().strip().splitlines()[-1])
sys.exit(0 if 0 < s['render_time'] <= s['wall_time'] else 1)" \
  || { echo "render_time is not a part of wall_time: $(tail -n 1 "$tmp/out.json")"; fail=1; }
# another extension than .mp4: exit 2 before simulating
"$bin/robot3d" run morphologies/caterpillar.urdf --video "$tmp/x.avi" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "name it \*.mp4" "$tmp/err" || { echo "--video x.avi: exit $rc"; fail=1; }
# no ffmpeg on PATH: exit 2, one line, nothing simulated (no summary on stdout)
out=$(PATH=/nonexistent "$bin/robot3d" run morphologies/caterpillar.urdf --video "$tmp/x.mp4" 2>"$tmp/err"); rc=$?
[ $rc -eq 2 ] || { echo "without ffmpeg: exit $rc, expected 2"; fail=1; }
[ -z "$out" ] || { echo "without ffmpeg it still simulated"; fail=1; }
[ "$(wc -l <"$tmp/err")" -eq 1 ] || { echo "without ffmpeg: stderr is not one line:"; cat "$tmp/err"; fail=1; }
"$bin/robot3d" run morphologies/caterpillar.urdf --video "$tmp/y.mp4" --size 12x >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || { echo "bad size: exit $rc, expected 2"; fail=1; }
exit $fail
