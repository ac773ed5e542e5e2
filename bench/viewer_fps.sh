#!/usr/bin/env bash
# The viewer's speed targets of issue 20, measured without a human: `candela view
# --benchmark-frames N` under xvfb-run (every frame the first after a 1° camera turn) on
#   - the Stanford bunny at 960×540, Phong                      (target ≥ 30 frames/s)
#   - a 1,048,576-triangle sphere at 1920×1080, Gouraud         (target ≥ 10 frames/s)
#   - the Cornell box at 480×480, the path tracer's first frame (target < 100 ms; full resolution,
#     --preview-budget 0)
# at `--spp 1` (the scenes ask 4 for the rasterizer's multisampling; the targets are about the
# interactive frame) and THREADS threads (default 2). bench/viewer_fps.sh [CANDELA] [THREADS] [N]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cli=${1:-$here/build/src/candela/app/candela}
threads=${2:-2}
n=${3:-60}
mesh=${TMPDIR:-/tmp}/candela-sphere-1M.ply
[ -s "$mesh" ] || python3 "$here/bench/sphere_ply.py" "$mesh" >/dev/null
echo "load: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
run() { xvfb-run -a -s '-screen 0 2000x1200x24' "$cli" view "$@" --spp 1 --threads "$threads" \
          --benchmark-frames "$n" 2>/dev/null | grep '^benchmark:'; }
run "$here/scenes/bunny.json" -m phong --res 960x540
run "$mesh" -m gouraud --res 1920x1080
run "$here/scenes/cornell-box.json" -m path --res 480x480 --preview-budget 0
