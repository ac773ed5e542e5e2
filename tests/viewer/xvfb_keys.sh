#!/usr/bin/env bash
# Drives the keys f, l and s of `candela view` in a real X window (run under xvfb-run by
# tests/viewer_test.cpp): CLI SCENE DIR. Saves DIR/<stem>-phong-0000.png (as loaded),
# -phong-0001.png (fog on: f), -phong-0002.png (fog off again, then l and a rightward drag: the
# light turned, not the camera), then 7 (the path tracer) and -path-0003.png with its .exr,
# then quits with q. Generous timeouts: CI has 2 cores.
set -u
cli=$1 scene=$2 dir=$3
cd "$dir" || exit 1
stem=$(basename "$scene" .json)
"$cli" view "$scene" -m phong --res 160x120 --threads 1 --spp 1 > view.log 2>&1 &
pid=$!
wid=
for _ in $(seq 1 600); do
  wid=$(xdotool search --name "candela view - " 2>/dev/null | head -n 1)
  [ -n "$wid" ] && break
  sleep 0.1
done
if [ -z "$wid" ]; then echo "xvfb_keys: no viewer window within 60 s"; cat view.log; kill "$pid"; exit 1; fi
xdotool windowfocus --sync "$wid" 2>/dev/null || xdotool windowfocus "$wid"
wait_for() {
  for _ in $(seq 1 600); do [ -s "$1" ] && return 0; sleep 0.1; done
  echo "xvfb_keys: $1 was not saved"; cat view.log; kill "$pid"; exit 1
}
save() { xdotool key --clearmodifiers s; wait_for "$1"; }
sleep 0.5
save "$stem-phong-0000.png"
xdotool key --clearmodifiers f
sleep 0.5
save "$stem-phong-0001.png"
xdotool key --clearmodifiers f
xdotool key --clearmodifiers l
sleep 0.3
xdotool mousemove --window "$wid" 55 60 mousedown 1
for x in 60 65 70 75 80 85 90 95 100 105; do xdotool mousemove --window "$wid" "$x" 60; sleep 0.05; done
xdotool mouseup 1
sleep 0.5
save "$stem-phong-0002.png"
xdotool key --clearmodifiers 7
sleep 1.5
save "$stem-path-0003.png"
wait_for "$stem-path-0003.exr"
xdotool key --clearmodifiers q
for _ in $(seq 1 600); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
wait "$pid"; rc=$?
cat view.log
exit $rc
