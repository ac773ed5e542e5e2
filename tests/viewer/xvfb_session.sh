#!/usr/bin/env bash
# Drives `candela view` in a real X window (run under xvfb-run by tests/viewer_test.cpp):
#   CLI SCENE DIR. Saves DIR/<stem>-phong-0000.png (before), -phong-0001.png (after a rightward
#   drag), -flat-0002.png (after the key 1), then quits with q. Generous timeouts: CI has 2 cores.
# shellcheck source-path=SCRIPTDIR source=xvfb_common.sh
source "$(dirname "$0")/xvfb_common.sh"
start_view -m phong --res 160x120 --threads 1
sleep 0.5
save "$stem-phong-0000.png"
drag_right
sleep 0.5
save "$stem-phong-0001.png"
xdotool key --clearmodifiers 1
sleep 0.5
save "$stem-flat-0002.png"
quit_view
