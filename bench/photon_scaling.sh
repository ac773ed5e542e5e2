#!/usr/bin/env bash
# Photon throughput and the photon kd-trees at 10^5, 10^6, 10^7 photons (bench/photon_bench.cpp):
# build time and k-nearest queries per second of nanoflann and of Candela's tree, photons traced
# per second through the Cornell box, the glass-sphere box's caustic map, all on one thread in
# CPU time (medians of REPS runs, default 3; further arguments go to photon_bench); and the peak
# memory of `candela render -m photon --photons 10000000` (GNU time).
# Writes OUT/photon-scaling.md (the table), OUT/photon-scaling.data (the medians: benchmark, N,
# CPU ms, queries/s, photons/s, bytes/photon, stored) and OUT/photon-scaling.svg (the log-log
# plot, drawn here with awk: no plotting package), OUT defaulting to docs/images; PLOT_ONLY=1
# redraws the plot from OUT/photon-scaling.data. Needs the build:
#   cmake --build build --target photon_bench candela_cli   (BUILD=dir to use another)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD:-$root/build}"
out="${OUT:-$root/docs/images}"
reps="${REPS:-3}"
bench="$build/bench/photon_bench"
candela="$build/src/candela/app/candela"
for exe in "$bench" "$candela"; do
  [[ -x "$exe" ]] || { echo "photon_scaling.sh: $exe is missing; build it first" >&2; exit 2; }
done
[[ -x /usr/bin/time ]] || { echo "photon_scaling.sh: needs GNU time at /usr/bin/time" >&2; exit 2; }
mkdir -p "$out"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

if [[ -n "${PLOT_ONLY:-}" ]]; then  # redraw the plot from the figures of the last run
  cp "$out/photon-scaling.data" "$tmp/medians"
else
"$bench" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
  --benchmark_format=csv "$@" > "$tmp/bench.csv" 2> "$tmp/bench.err" || { cat "$tmp/bench.err" >&2; exit 1; }

# Peak resident memory of a photon render with 10^7 global photons (plus the default 2·10^5
# caustic ones), at one pixel so that the maps dominate.
/usr/bin/time -f "%M %e" -o "$tmp/mem" "$candela" render "$root/scenes/cornell-box.json" -m photon \
  --photons 10000000 --res 1x1 --spp 1 -o "$tmp/one.exr" > /dev/null 2>&1
read -r peak_kb mem_wall < "$tmp/mem"

# The medians, one line per benchmark: name N cpu_ms queries/s photons/s bytes/photon.
awk -F, '
  NR == 1 { for (i = 1; i <= NF; ++i) { h = $i; gsub(/"/, "", h); col[h] = i } next }
  $1 ~ /_median"?$/ {
    name = $1; gsub(/"/, "", name); sub(/_median$/, "", name)
    split(name, part, "/")
    ms = $col["cpu_time"]; if ($col["time_unit"] == "us") ms /= 1000
    printf "%s %s %.3f %s %s %s %s\n", part[1], part[2], ms, $col["queries/s"] + 0,
      $col["photons/s"] + 0, $col["bytes/photon"] + 0, $col["stored"] + 0
  }' "$tmp/bench.csv" > "$tmp/medians"

{
  echo "One thread, CPU time, medians of $reps runs; $(nproc) cores shared with other work,"
  echo "load average $(cut -d' ' -f1-3 /proc/loadavg) at the end; $(date -u +%Y-%m-%d)."
  echo "Photons for the trees: uniform on the faces of a unit cube; queries: k = 50 within 0.1 at"
  echo "2^16 photon positions. Traced: scenes/cornell-box.json, depth 8, every diffuse hit stored."
  echo
  echo "| photons | build nanoflann (ms) | build Candela (ms) | nanoflann ÷ Candela | k-NN nanoflann (queries/s) | k-NN Candela (queries/s) | Candela ÷ nanoflann | traced (photons/s) |"
  echo "|---|---|---|---|---|---|---|---|"
  awk '
    $1 == "caustic_map" { caustic[++nc] = sprintf("%.0e emitted: %d stored, %.0f ms", $2, $7, $3); next }
    { key = $1 " " $2; ms[key] = $3; q[key] = $4; ps[key] = $5; if ($6 > 0) bp = $6; n[$2] = 1 }
    END {
      for (x in n) order[++m] = x + 0
      for (i = 1; i <= m; ++i) for (j = i + 1; j <= m; ++j) if (order[j] < order[i]) { t = order[i]; order[i] = order[j]; order[j] = t }
      for (i = 1; i <= m; ++i) {
        x = order[i]
        printf "| %.0e | %.1f | %.1f | %.2f | %.0f | %.0f | %.2f | %.0f |\n", x,
          ms["build_nanoflann " x], ms["build_candela " x], ms["build_nanoflann " x] / ms["build_candela " x],
          q["knn_nanoflann " x], q["knn_candela " x], q["knn_candela " x] / q["knn_nanoflann " x],
          ps["trace_photons " x]
      }
      printf "\nThe caustic map of scenes/cornell-glass-sphere.json (one thread):"
      for (i = 1; i <= nc; ++i) printf " %s%s", caustic[i], i < nc ? ";" : "."
      printf "\n\nA stored photon: %d bytes (position, incoming direction, RGB power as float32, and the tree'"'"'s split-axis byte).\n", bp
    }' "$tmp/medians"
  echo "Peak memory of \`candela render scenes/cornell-box.json -m photon --photons 10000000 --res 1x1 --spp 1\`"
  echo "(10^7 global + 2·10^5 caustic photons emitted): $((peak_kb / 1024)) MiB resident, $mem_wall s wall."
} > "$out/photon-scaling.md.partial"
mv "$out/photon-scaling.md.partial" "$out/photon-scaling.md"
cp "$tmp/medians" "$out/photon-scaling.data"
fi

# The plot: build time (ms) and k-NN time per query (µs) of both trees, and tracing time per
# photon (µs), against the photon count, log-log.
awk -v W=720 -v H=440 '
  function X(n) { return 80 + (log(n) / log(10) - 5) / 2 * (W - 260) }
  function Y(v) { return H - 50 - (log(v) / log(10) + 1) / 5 * (H - 90) }
  $1 == "caustic_map" { next }
  { key = $1; n = $2 + 0
    if (key ~ /^build/) v = $3; else if (key ~ /^knn/) v = 1e6 / $4; else v = 1e6 / $5
    pts[key] = pts[key] sprintf("%.1f,%.1f ", X(n), Y(v)); last[key] = sprintf("%.1f %.1f", X(n), Y(v)) }
  END {
    print "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" W "\" height=\"" H "\" font-family=\"sans-serif\" font-size=\"12\">"
    print "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>"
    for (e = -1; e <= 4; ++e) {
      y = Y(10 ^ e); printf "<line x1=\"80\" x2=\"%d\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>", W - 180, y, y
      printf "<text x=\"74\" y=\"%.1f\" text-anchor=\"end\">1e%d</text>\n", y + 4, e }
    for (e = 5; e <= 7; ++e) {
      x = X(10 ^ e); printf "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"40\" y2=\"%d\" stroke=\"#ddd\"/>", x, x, H - 50
      printf "<text x=\"%.1f\" y=\"%d\" text-anchor=\"middle\">1e%d</text>\n", x, H - 32, e }
    printf "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">photons</text>\n", (W - 100) / 2, H - 12
    print "<text x=\"80\" y=\"24\">build: ms · k-NN: µs per query · traced: µs per photon (one thread, CPU time)</text>"
    split("build_nanoflann build_candela knn_nanoflann knn_candela trace_photons", keys, " ")
    split("#d62728 #1f77b4 #ff9896 #aec7e8 #2ca02c", colour, " ")
    split("build, nanoflann;build, Candela;k-NN, nanoflann;k-NN, Candela;traced", label, ";")
    for (i = 1; i <= 5; ++i) {
      k = keys[i]; if (!(k in pts)) continue
      dash = k ~ /nanoflann/ ? " stroke-dasharray=\"6 4\"" : ""
      printf "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"2\"%s points=\"%s\"/>\n", colour[i], dash, pts[k]
      split(last[k], p, " ")
      printf "<text x=\"%d\" y=\"%d\" fill=\"%s\">%s</text>\n", W - 132, 60 + 20 * i, colour[i], label[i]
      printf "<line x1=\"%d\" x2=\"%d\" y1=\"%d\" y2=\"%d\" stroke=\"%s\" stroke-width=\"2\"%s/>\n", W - 166, W - 138, 56 + 20 * i, 56 + 20 * i, colour[i], dash
    }
    print "</svg>"
  }' "$tmp/medians" > "$out/photon-scaling.svg"
cat "$out/photon-scaling.md"
echo "$out/photon-scaling.svg"
