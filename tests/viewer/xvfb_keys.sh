#!/usr/bin/env bash
# Drives the keys f, l and s of `candela view` in a real X window (run under xvfb-run by
# tests/viewer_test.cpp): CLI SCENE DIR. Saves DIR/<stem>-phong-0000.png (as loaded),
# -phong-0001.png (fog on: f), -phong-0002.png (fog off again, then l and a rightward drag: the
# light turned, not the camera), then 7 (the path tracer) and -path-0003.png with its .exr,
# then quits with q. Generous timeouts: CI has 2 cores.
# shellcheck source-path=SCRIPTDIR source=xvfb_common.sh
source "$(dirname "$0")/xvfb_common.sh"
start_view -m phong --res 160x120 --threads 1 --spp 1
sleep 0.5
save "$stem-phong-0000.png"
xdotool key --clearmodifiers f
sleep 0.5
save "$stem-phong-0001.png"
xdotool key --clearmodifiers f
xdotool key --clearmodifiers l
sleep 0.3
drag_right
sleep 0.5
save "$stem-phong-0002.png"
xdotool key --clearmodifiers 7
sleep 1.5
save "$stem-path-0003.png"
wait_for "$stem-path-0003.exr"
quit_view
