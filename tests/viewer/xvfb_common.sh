# shellcheck shell=bash
# What the scripts here share (sourced; each is run under xvfb-run by tests/viewer_test.cpp as
# SCRIPT CLI SCENE DIR): `candela view` started in DIR and driven with xdotool. Generous timeouts
# (60 s each): CI has 2 cores. A failure prints the viewer's log and ends the script with 1.
set -u
cli=$1 scene=$2 dir=$3
cd "$dir" || exit 1
# shellcheck disable=SC2034  # stem: for the scripts that source this
stem=$(basename "$scene" .json)
me=$(basename "$0" .sh)

# fail MESSAGE: says it, prints the viewer's log, stops the viewer and exits 1.
fail() {
  echo "$me: $1"; cat view.log
  [ -n "${pid:-}" ] && kill "$pid"
  exit 1
}

# start_view ARGS...: `CLI view SCENE ARGS...` in the background (its output in view.log); waits
# for its window and focuses it. Sets pid and wid.
start_view() {
  "$cli" view "$scene" "$@" > view.log 2>&1 &
  pid=$!
  wid=
  for _ in $(seq 1 600); do
    wid=$(xdotool search --name "candela view - " 2>/dev/null | head -n 1)
    [ -n "$wid" ] && break
    sleep 0.1
  done
  [ -n "$wid" ] || fail "no viewer window within 60 s"
  xdotool windowfocus --sync "$wid" 2>/dev/null || xdotool windowfocus "$wid"
}

# wait_for FILE: until FILE is written (not empty).
wait_for() {
  for _ in $(seq 1 600); do [ -s "$1" ] && return 0; sleep 0.1; done
  fail "$1 was not saved"
}

# save FILE: the key s, which saves the picture as FILE.
save() { xdotool key --clearmodifiers s; wait_for "$1"; }

# drag_right: the left button pressed at (55, 60) and moved right to (105, 60).
drag_right() {
  xdotool mousemove --window "$wid" 55 60 mousedown 1
  for x in 60 65 70 75 80 85 90 95 100 105; do xdotool mousemove --window "$wid" "$x" 60; sleep 0.05; done
  xdotool mouseup 1
}

# quit_view: the key q; waits for the viewer to end, prints its log and exits with its status.
quit_view() {
  xdotool key --clearmodifiers q
  for _ in $(seq 1 600); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  wait "$pid"; rc=$?
  cat view.log
  exit $rc
}
