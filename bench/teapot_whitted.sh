#!/usr/bin/env bash
# The Bézier teapot, old build against new: alternated renders of scenes/teapot.json, per binary
# the median over the runs of wall and user CPU seconds (GNU time), and the ratios OLD ÷ NEW of
# those medians. Alternating the binaries spreads a shared machine's drift over both alike.
#
#   bench/teapot_whitted.sh OLD_BIN NEW_BIN [ROUNDS] [-- RENDER_ARGS ...]
#     OLD_BIN, NEW_BIN  candela executables (copy the old one aside before rebuilding)
#     ROUNDS            runs of each (default 3)
#     RENDER_ARGS       default: -m whitted --res 640x480 (e.g. -- -m path --spp 4 --res 320x240)
#   TEAPOT_KEEP=DIR     also keeps each binary's last image there (old.png, new.png)
#
# Needs /usr/bin/time (GNU time) and python3. Run from anywhere; the scene is the checkout's.
set -euo pipefail

usage() { echo "usage: teapot_whitted.sh OLD_BIN NEW_BIN [ROUNDS] [-- RENDER_ARGS ...]" >&2; exit 2; }
[ $# -ge 2 ] || usage
old=$1 new=$2
shift 2
rounds=3
if [ $# -gt 0 ] && [ "$1" != "--" ]; then rounds=$1; shift; fi
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || usage
args=(-m whitted --res 640x480)
if [ $# -gt 0 ]; then
    [ "$1" = "--" ] || usage
    shift
    [ $# -gt 0 ] && args=("$@")
fi
for b in "$old" "$new"; do [ -x "$b" ] || { echo "teapot_whitted: $b is not an executable" >&2; exit 2; }; done
[ -x /usr/bin/time ] || { echo "teapot_whitted: needs GNU time at /usr/bin/time" >&2; exit 2; }

root=$(cd "$(dirname "$0")/.." && pwd)
scene=$root/scenes/teapot.json
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

for ((r = 1; r <= rounds; ++r)); do
    for side in old new; do
        bin=$old
        [ $side = new ] && bin=$new
        /usr/bin/time -f "%e %U" -o "$tmp/$side.$r" "$bin" render "$scene" "${args[@]}" \
            -o "$tmp/$side.png" > /dev/null 2>&1
        echo "round $r $side: $(cat "$tmp/$side.$r") (wall s, user s)" >&2
    done
done
if [ -n "${TEAPOT_KEEP:-}" ]; then
    mkdir -p "$TEAPOT_KEEP"
    cp "$tmp/old.png" "$tmp/new.png" "$TEAPOT_KEEP/"
fi

python3 - "$tmp" "$rounds" "${args[*]}" <<'PY'
import statistics, sys
tmp, rounds, args = sys.argv[1], int(sys.argv[2]), sys.argv[3]
med = {}
for side in ("old", "new"):
    runs = [tuple(map(float, open(f"{tmp}/{side}.{r}").read().split()[-2:])) for r in range(1, rounds + 1)]
    med[side] = (statistics.median(w for w, _ in runs), statistics.median(u for _, u in runs))
print(f"teapot.json {args}, median of {rounds} alternated runs")
print(f"  old  wall {med['old'][0]:8.2f} s  user {med['old'][1]:8.2f} s")
print(f"  new  wall {med['new'][0]:8.2f} s  user {med['new'][1]:8.2f} s")
print(f"  old / new  wall {med['old'][0] / med['new'][0]:6.2f}x  user {med['old'][1] / med['new'][1]:6.2f}x")
PY
