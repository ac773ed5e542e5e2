#!/usr/bin/env bash
# Builds the whole test suite with AddressSanitizer and UBSan (CANDELA_SANITIZE: every report is
# fatal, -fno-sanitize-recover=all) in build-asan and runs it with ctest: what CI runs after the
# normal tests (.ci/run). LeakSanitizer ignores the libraries' own allocations at exit
# (scripts/lsan.supp). Left out: CMakeConsumer, which builds Candela again as another project's
# dependency, without the sanitizers; the normal run covers it. Optimised at -O1 with line tables
# only (-g1: file:line in every report, no variable info): on this machine a translation unit
# compiled in about half the time it took at RelWithDebInfo's -O2 -g (docs/fuzzing.md).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${CANDELA_JOBS:-$(nproc)}
bash scripts/setup.sh
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
start=$(date +%s)
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCANDELA_SANITIZE=ON \
  -DCANDELA_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
cmake --build build-asan -j"$jobs"
built=$(date +%s)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp:print_suppressions=0}
status=0
ctest --test-dir build-asan --output-on-failure -j"$jobs" -E '^CMakeConsumer\.' --timeout 1800 || status=$?
end=$(date +%s)
echo "test-asan: build $((built - start)) s, ctest $((end - built)) s" >&2
exit $status
