#!/usr/bin/env bash
# Instructions per ray of the BVH's traversal and of Embree's rtcOccluded1 / rtcIntersect1,
# counted by valgrind's callgrind (exact and repeatable, where timings on a shared machine swing by
# ±15 %). Under valgrind both sides run their AVX2 code (valgrind has no AVX-512).
#
#   bench/accel_instructions.sh [BUILD_DIR] [CASE] [MESH]
#     BUILD_DIR  where accel_bench was built (default build)
#     CASE       shadow (default), incoherent or primary
#     MESH       bunny (default) or procedural (the 1M-triangle mesh: minutes under valgrind)
#
# Prints, per ray, inclusive of everything they call: the BVH's entry point that accel_bench
# times (Intersector::occluded for shadow rays, PrimitiveQuery::intersect otherwise) and, when
# accel_bench was built with Embree, Embree's (rtcOccluded1, rtcIntersect1).
# Needs valgrind (bench/setup-peers.sh installs it).
set -euo pipefail

build=${1:-build}
case=${2:-shadow}
mesh=${3:-bunny}
bench="$build/bench/accel_bench"
[ -x "$bench" ] || { echo "accel_instructions: no $bench (build the accel_bench target)" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "accel_instructions: valgrind is missing (bench/setup-peers.sh)" >&2; exit 2; }

# (--min-rays 1: every ray traced once per timed run, so that the counts divide by the rays.)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
valgrind --tool=callgrind --callgrind-out-file="$out/cg" "$bench" --structures bvh --repeat 1 --min-rays 1 \
    --threads 1 --meshes "$mesh" --cases "$case" > "$out/log" 2>&1
rays=$(awk -v c="$case" '$1 == c && $2 == "bvh" { print $4 }' "$out/log")
[ -n "$rays" ] || { echo "accel_instructions: accel_bench printed no $case row" >&2; cat "$out/log" >&2; exit 1; }

# The timed calls: Intersector::occluded for shadow rays, PrimitiveQuery::intersect otherwise (not
# the untimed Intersector::intersect pass that counts nodes and primitives for the table).
if [ "$case" = shadow ]; then bvh='::occluded(candela::accel::Ray'; peer=rtcOccluded1; else bvh='PrimitiveQuery::intersect('; peer=rtcIntersect1; fi
callgrind_annotate --inclusive=yes "$out/cg" 2>/dev/null | awk -v rays="$rays" -v bvh="$bvh" -v peer="$peer" '
    index($0, bvh) || $0 ~ ":" peer " " {
        n = $1; gsub(",", "", n)
        who = index($0, bvh) ? "bvh " (peer == "rtcOccluded1" ? "Intersector::occluded" : "PrimitiveQuery::intersect") : "embree " peer
        if (!(who in seen)) { seen[who] = 1; printf "%-32s %8.1f instructions per ray (%s rays)\n", who, n / rays, rays }
    }'
