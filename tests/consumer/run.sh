#!/usr/bin/env bash
# ctest driver: builds the consumer both ways against this checkout and runs it.
set -euo pipefail
root=$1; build=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$root/tests/consumer" -B "$work/pkg" -DCANDELA_VIA=package -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/pkg" -j2 >/dev/null
"$work/pkg/consumer"
cmake -S "$root/tests/consumer" -B "$work/sub" -DCANDELA_VIA=subdirectory -DCANDELA_ROOT="$root" >/dev/null
cmake --build "$work/sub" -j2 --target consumer >/dev/null
"$work/sub/consumer"
