#!/usr/bin/env bash
# Candela's photon mapping against POV-Ray 3.7's (its photons {} block) on the glass-sphere Cornell
# box: scenes/cornell-glass-sphere.json vs bench/povray/cornell-glass-sphere.pov. The issue's
# "time to a caustic of equal photon count": POV-Ray shoots photons only at the glass sphere
# (its photon target), Candela emits them from the lamp by power and keeps those that pass through
# the sphere (L S+ D), so at equal *stored* caustic photons Candela traces ~30× more.
#   Candela: photon_bench's caustic_map/10^7 (10^7 photons emitted, one thread, CPU time: tracing
#            and the kd-tree), run here, and its `stored` count;
#   POV-Ray: its photon pass (+WT1; POV-Ray still shoots photons on several threads) with
#            `count` set so that it stores about as many: the CPU-seconds of its "Photon Time"
#            line and its "Surface photons stored".
# Then both pictures at DOC_RES (default 384x384) into docs/images/: Candela's -m photon with
# 0 gather rays (direct light, the caustic map, mirrors and glass: what POV-Ray computes without
# its radiosity), 16 spp, and POV-Ray with 4×4 antialiasing. REPS repetitions (default 3),
# medians. Needs: cmake --build build --target photon_bench candela_cli; povray
# (bench/setup-peers.sh).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD:-$root/build}"
reps="${REPS:-3}"
res="${DOC_RES:-384x384}"
w="${res%x*}"; h="${res#*x}"
command -v povray > /dev/null || { echo "photon_vs_povray.sh: povray not found; run bench/setup-peers.sh" >&2; exit 2; }
for exe in "$build/bench/photon_bench" "$build/src/candela/app/candela"; do
  [[ -x "$exe" ]] || { echo "photon_vs_povray.sh: $exe is missing; build it first" >&2; exit 2; }
done
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

"$build/bench/photon_bench" --benchmark_filter='caustic_map/10000000$' \
  --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
  --benchmark_format=csv > "$tmp/candela.csv" 2> /dev/null
read -r candela_ms candela_stored < <(awk -F, '
  NR == 1 { for (i = 1; i <= NF; ++i) { c = $i; gsub(/"/, "", c); col[c] = i } next }
  $1 ~ /_median/ { print $col["cpu_time"], $col["stored"] }' "$tmp/candela.csv")

# POV-Ray stores about 0.57 photons per `count` in this scene (measured); aim at Candela's count.
count=$(awk -v s="$candela_stored" 'BEGIN { printf "%d", s / 0.57 }')
pov() {  # out.png width height threads [flags...]
  local out="$1" pw="$2" ph="$3" threads="$4"
  shift 4
  povray "+I$root/bench/povray/cornell-glass-sphere.pov" "+O$out" "+W$pw" "+H$ph" -D "+WT$threads" \
    "Declare=PHOTONS=$count" File_Gamma=sRGB "$@" > "$tmp/pov.log" 2>&1
}
for ((r = 0; r < reps; ++r)); do
  pov "$tmp/pov.png" 1 1 1
  grep -A1 -E 'Photon Time:' "$tmp/pov.log" | grep -Eo '[0-9.]+ CPU-seconds' | grep -Eo '[0-9.]+' >> "$tmp/pov.times"
done
pov_s=$(median < "$tmp/pov.times")
pov_stored=$(grep -E 'Surface photons stored' "$tmp/pov.log" | grep -Eo '[0-9]+' | tail -1)
pov_shot=$(grep -E 'Number of photons shot' "$tmp/pov.log" | grep -Eo '[0-9]+' | tail -1)

echo "caustic of the glass-sphere Cornell box, one thread, medians of $reps ($(nproc) cores shared with other work):"
printf "  Candela: 10^7 photons emitted, %s stored in the caustic map: %.2f s (CPU)\n" "$candela_stored" "$(awk -v m="$candela_ms" 'BEGIN { print m / 1000 }')"
printf "  POV-Ray: count %s, %s shot, %s stored: %s s (CPU, its photon pass)\n" "$count" "$pov_shot" "$pov_stored" "$pov_s"

if [[ "$res" != "0" ]]; then
  pov "$root/docs/images/cornell-glass-sphere-povray.png" "$w" "$h" "$(nproc)" +A0.0 +AM1 +R4
  sed 's/"render": {/"render": {"photon": {"photons": 0, "caustic_photons": 10000000, "gather_rays": 0, "max_depth": 16}, /' \
    "$root/scenes/cornell-glass-sphere.json" > "$tmp/scene.json"
  "$build/src/candela/app/candela" render "$tmp/scene.json" -m photon --res "$res" --spp 16 \
    -o "$root/docs/images/cornell-glass-sphere-photon.png" > /dev/null
  echo "  pictures: docs/images/cornell-glass-sphere-photon.png, docs/images/cornell-glass-sphere-povray.png"
fi
