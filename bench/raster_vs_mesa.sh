#!/usr/bin/env bash
# Runs candela_raster_bench with repetitions and prints the median wall time of each row and the
# Candela/Mesa ratios of the medians (the binary's own summary at the end).
#
#   bench/raster_vs_mesa.sh [path/to/candela_raster_bench] [extra benchmark flags...]
#
# Defaults: the binary in build-bench/bench/ (or build/bench/), 5 repetitions. Environment:
#   REPS=N            repetitions (default 5)
#   MIN_TIME=S        minimum seconds per repetition (default 2; a warm Candela frame takes ~0.1–0.3 s)
#   CANDELA_BENCH_THREADS=N  threads for both Candela and llvmpipe (default: all cores)
#   GALLIUM_DRIVER    llvmpipe (default) or softpipe — Mesa's rasterizer
#   LP_NUM_THREADS    llvmpipe's thread count (default: all cores)
# Run it on an otherwise idle machine; the medians of noisy shared machines vary by ±10 %.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin=""
if [ $# -gt 0 ] && [ -x "$1" ] && [ ! -d "$1" ]; then
  bin="$1"
  shift
else
  for candidate in "$root/build-bench/bench/candela_raster_bench" "$root/build/bench/candela_raster_bench"; do
    if [ -x "$candidate" ]; then
      bin="$candidate"
      break
    fi
  done
fi
if [ -z "$bin" ]; then
  echo "raster_vs_mesa: candela_raster_bench not found; build it first:" >&2
  echo "  cmake -S $root -B $root/build-bench -DCANDELA_BUILD_APP=OFF && cmake --build $root/build-bench -j2" >&2
  exit 2
fi

echo "raster_vs_mesa: $bin, ${REPS:-5} repetitions of >= ${MIN_TIME:-2} s, GALLIUM_DRIVER=${GALLIUM_DRIVER:-(default)}, LP_NUM_THREADS=${LP_NUM_THREADS:-(default)}, CANDELA_BENCH_THREADS=${CANDELA_BENCH_THREADS:-(all cores)}" >&2
exec "$bin" --benchmark_repetitions="${REPS:-5}" --benchmark_min_time="${MIN_TIME:-2}" \
  --benchmark_report_aggregates_only=true "$@"
