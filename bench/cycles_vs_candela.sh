#!/usr/bin/env bash
# Candela's path tracer against Blender Cycles (issue "The rendering equation", "Against Blender
# Cycles"): McGuire's Cornell box (assets/cornell-box/mcguire, its own emissive quad the only
# light) as bench/cycles/cornell-box.json for Candela and built by bench/cycles/cornell_box.py in
# Blender: same geometry, camera, reflectances, emission, resolution, spp and bounces, box pixel
# filter, linear EXR, no denoising, no adaptive sampling, no clamping.
#
#   bench/cycles_vs_candela.sh [path/to/candela]
#
# Reports, for each spp in SPPS and each thread count:
#   - Candela's and Cycles' render time (Cycles: bpy.ops.render.render alone; Blender's start-up and
#     scene building are reported separately, as the median wall time of an empty script), medians
#     of REPS runs, and samples per second (pixels·spp / render time) with the Candela/Cycles ratio;
#   - the relative difference of the mean radiance per channel, over the whole image and over the
#     pixels that see neither the light (radiance > 2) nor its outline (its few pixels dominate
#     the whole-image mean, and how the light's edge falls into pixels is not light transport);
#   - each image's RMSE against a reference (Candela at REF_SPP, rendered once), so that "which
#     renderer reaches a given RMSE first" reads off the (time, RMSE) pairs.
# Bounces: Candela's render.path.max_depth = BOUNCES gathers light (emission and next-event
# estimation) at BOUNCES surface vertices; Cycles' max_bounces = 0 already gathers at the first, so
# Cycles gets max_bounces = BOUNCES − 1 — the same set of paths.
# Environment: RES=WxH (512x512) SPPS="16 64 256" REF_SPP=4096 BOUNCES=8 THREADS="2" REPS=3
# Blender comes from bench/setup-peers.sh (Debian package blender).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
candela="${1:-$root/build/src/candela/app/candela}"
compare="$(dirname "$candela")/../../../bench/exr_compare"
[ -x "$compare" ] || compare="$root/build/bench/exr_compare"
for tool in "$candela" "$compare"; do
  if [ ! -x "$tool" ]; then
    echo "cycles_vs_candela: $tool not found; build with: cmake --build build -j2" >&2
    exit 2
  fi
done
if ! command -v blender >/dev/null; then
  echo "cycles_vs_candela: blender not found; run bench/setup-peers.sh" >&2
  exit 2
fi

RES="${RES:-512x512}"; W="${RES%x*}"; H="${RES#*x}"
SPPS="${SPPS:-16 64 256}"
REF_SPP="${REF_SPP:-4096}"
BOUNCES="${BOUNCES:-8}"
THREADS="${THREADS:-2}"
REPS="${REPS:-3}"
obj="$root/assets/cornell-box/mcguire/CornellBox-Original.obj"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# Candela's scene with the benchmark's bounces.
python3 - "$root/bench/cycles/cornell-box.json" "$tmp/scene.json" "$BOUNCES" <<'PY'
import json, os, sys
src, dst, bounces = sys.argv[1], sys.argv[2], int(sys.argv[3])
s = json.load(open(src))
for shape in (x for x in s["shapes"] if "file" in x):
    shape["file"] = os.path.normpath(os.path.join(os.path.dirname(src), shape["file"]))
s["render"]["path"] = {"max_depth": bounces}
json.dump(s, open(dst, "w"))
PY

median() { sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
now() { date +%s.%N; }

candela_run() {  # spp threads out.exr -> prints seconds
  local t0 t1
  t0=$(now)
  "$candela" render "$tmp/scene.json" -m path --res "${W}x${H}" --spp "$1" --threads "$2" \
    ${SEED_FLAGS:-} -o "$3" >/dev/null 2>&1
  t1=$(now)
  echo "$t1 - $t0" | bc -l
}
cycles_run() {  # spp threads out.exr -> prints render seconds
  blender -b --factory-startup -P "$root/bench/cycles/cornell_box.py" -- \
    "$obj" "$3" "$W" "$H" "$1" "$((BOUNCES - 1))" "$2" 2>&1 | awk '/cycles-render-seconds/ {print $2}'
}

echo "# Cornell box ${W}x${H}, ${BOUNCES} bounces, box filter; medians of ${REPS} runs"
startup=$(for r in $(seq "$REPS"); do
  t0=$(now); blender -b --factory-startup --python-expr "pass" >/dev/null 2>&1; t1=$(now)
  echo "$t1 - $t0" | bc -l; done | median)
printf "blender start-up (empty script, wall): %.2f s\n" "$startup"

echo "reference: candela at ${REF_SPP} spp, another seed ..."
SEED_FLAGS="--seed 977" candela_run "$REF_SPP" "$(nproc)" "$tmp/ref.exr" >/dev/null

printf "\n| spp | threads | Candela s | Cycles s | Candela Msamples/s | Cycles Msamples/s | ratio | mean diff R G B (Candela vs Cycles) | same, off the light | RMSE Candela | RMSE Cycles |\n"
printf "|---|---|---|---|---|---|---|---|---|---|---|\n"
for spp in $SPPS; do
  for t in $THREADS; do
    tc=$(for r in $(seq "$REPS"); do candela_run "$spp" "$t" "$tmp/c.exr"; done | median)
    ty=$(for r in $(seq "$REPS"); do cycles_run "$spp" "$t" "$tmp/y.exr"; done | median)
    diff=$("$compare" "$tmp/c.exr" "$tmp/y.exr" 2 | awk '/^reldiff / {printf "%+.2f%% %+.2f%% %+.2f%%", 100*$2, 100*$3, 100*$4}')
    off=$("$compare" "$tmp/c.exr" "$tmp/y.exr" 2 | awk '/^reldiff_off/ {printf "%+.2f%% %+.2f%% %+.2f%%", 100*$2, 100*$3, 100*$4}')
    [ -n "${KEEP:-}" ] && cp "$tmp/c.exr" "$KEEP-candela-$spp.exr" && cp "$tmp/y.exr" "$KEEP-cycles-$spp.exr"
    rc=$("$compare" "$tmp/c.exr" "$tmp/ref.exr" | awk '/rmse/ {print $2}')
    ry=$("$compare" "$tmp/y.exr" "$tmp/ref.exr" | awk '/rmse/ {print $2}')
    samples=$(echo "$W * $H * $spp" | bc)
    sc=$(echo "$samples / $tc / 1000000" | bc -l)
    sy=$(echo "$samples / $ty / 1000000" | bc -l)
    printf "| %d | %d | %.2f | %.2f | %.2f | %.2f | %.2f | %s | %s | %.4f | %.4f |\n" \
      "$spp" "$t" "$tc" "$ty" "$sc" "$sy" "$(echo "$sc / $sy" | bc -l)" "$diff" "$off" "$rc" "$ry"
  done
done
echo
echo "Candela's time is its whole process (load, BVH build, render, EXR write); Cycles' is its render call alone."
