#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, clang, ASan + UBSan) in build-fuzz and runs each for
# SECONDS (default 60), one after the other. The targets are discovered, not listed here: every
# fuzz_TARGET executable the build leaves in build-fuzz/tests/fuzz (so a target added to
# tests/fuzz/CMakeLists.txt is run without a change here). For each: first over its saved regressions
# (tests/fuzz/regressions/TARGET), then fuzzing from its seed corpus (tests/fuzz/seed-corpus.sh)
# with its dictionary. A crash, sanitizer report, uncaught exception other than candela::Error,
# input slower than -timeout or allocation past -rss_limit_mb is a finding: the script prints
# libFuzzer's report and the input (base64 and a hexdump), goes on with the other targets and
# exits 1 at the end. What CI runs (.ci/run); docs/fuzzing.md says what it has found.
#   scripts/fuzz.sh [SECONDS] [TARGET...]
# Environment: FUZZ_TIMEOUT (s per input, 10), FUZZ_RSS_MB (2048), FUZZ_MAX_LEN (65536),
# FUZZ_OUT (build-fuzz/fuzz-out: corpora, logs and crashing inputs), FUZZ_SEED (libFuzzer's
# -seed, 1; a fixed seed does not make two runs equal: libFuzzer weighs inputs by how long they
# ran, so a loaded machine mutates differently. A finding replays from the input it prints).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
timeout_s=${FUZZ_TIMEOUT:-10}
rss_mb=${FUZZ_RSS_MB:-2048}
max_len=${FUZZ_MAX_LEN:-65536}
seed=${FUZZ_SEED:-1}
jobs=${CANDELA_JOBS:-2}

bash scripts/setup-fuzz.sh
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCANDELA_FUZZ=ON -DCANDELA_BUILD_TESTS=OFF -DCANDELA_BUILD_BENCH=OFF -DCANDELA_BUILD_APP=OFF \
  "${launcher[@]}" >/dev/null
cmake --build build-fuzz -j"$jobs" --target fuzz
if [ ${#targets[@]} -eq 0 ]; then
  mapfile -t targets < <(find build-fuzz/tests/fuzz -maxdepth 1 -type f -name 'fuzz_*' -perm -u+x \
                           -printf '%f\n' | sed 's/^fuzz_//' | sort)
  if [ ${#targets[@]} -eq 0 ]; then
    echo "fuzz: no fuzz_* targets in build-fuzz/tests/fuzz" >&2
    exit 1
  fi
fi
echo "==== fuzz targets (${#targets[@]}): ${targets[*]}"

out=${FUZZ_OUT:-build-fuzz/fuzz-out}
mkdir -p "$out"
out=$(cd "$out" && pwd)
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_stack_use_after_return=1:handle_abort=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp:print_suppressions=0}

# Prints the input that libFuzzer saved for a finding, so that a CI log is enough to reproduce it.
show_input() {
  local f=$1
  echo "---- reproducer: $f ($(stat -c %s "$f") bytes); to replay it:"
  echo "     base64 -d > crash.bin <<'B64' ... B64; build-fuzz/tests/fuzz/fuzz_$2 crash.bin"
  echo "---- base64"
  base64 "$f" | head -c 20000
  echo
  echo "---- hexdump (first 1 KiB)"
  head -c 1024 "$f" | od -A x -t x1z -v
}

# The targets' scratch folders (tests/fuzz/fuzz_support.h): a target stopped by a timeout
# leaves its own behind, so they live here rather than in /tmp.
export TMPDIR=$out/tmp
rm -rf "$TMPDIR"
mkdir -p "$TMPDIR"

# The gist of a libFuzzer log: what went wrong and the first frames in the loaders and the
# libraries they call (the full log stays in $out).
report() {
  grep -E 'ERROR:|SUMMARY:|runtime error:|what\(\):|out-of-memory|timeout after|Test unit written' "$1" |
    head -n 8 | cut -c1-300
  grep -E '^ +#[0-9]+ ' "$1" | grep -E 'candela|stb_image|tiny_gltf|tiny_obj|Imf' | head -n 8 |
    sed -E 's/ \(BuildId: [0-9a-f]+\)//' | cut -c1-300
}

findings=0
summary=()
for t in "${targets[@]}"; do
  bin=build-fuzz/tests/fuzz/fuzz_$t
  flags=(-timeout="$timeout_s" -rss_limit_mb="$rss_mb" -max_len="$max_len" -print_final_stats=1)
  [ -f "tests/fuzz/$t.dict" ] && flags+=(-dict="tests/fuzz/$t.dict")
  # 1. The saved regressions: each must load or throw candela::Error.
  if compgen -G "tests/fuzz/regressions/$t/*" >/dev/null; then
    for r in tests/fuzz/regressions/"$t"/*; do
      [ "$(basename "$r")" = README.md ] && continue
      if ! "$bin" -timeout="$timeout_s" -rss_limit_mb="$rss_mb" "$r" >"$out/$t-regression.log" 2>&1; then
        echo "==== fuzz $t: FINDING: regression input $r"
        report "$out/$t-regression.log"
        findings=$((findings + 1))
        summary+=("$t: regression $r fails")
      fi
    done
  fi
  # 2. Fuzzing from the seeds for $seconds.
  seeds=$out/$t-seeds corpus=$out/$t-corpus artifacts=$out/$t-artifacts
  rm -rf "$seeds" "$artifacts"
  mkdir -p "$corpus" "$artifacts"
  bash tests/fuzz/seed-corpus.sh "$t" "$seeds"
  echo "==== fuzz $t: ${seconds}s"
  start=$(date +%s)
  status=0
  "$bin" "${flags[@]}" -seed="$seed" -max_total_time="$seconds" -artifact_prefix="$artifacts/" \
    "$corpus" "$seeds" >"$out/$t.log" 2>&1 || status=$?
  took=$(( $(date +%s) - start ))
  stats=$(grep -E '^#[0-9]+' "$out/$t.log" | tail -n 1 || true)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/$t.log" | tail -n 1)
  echo "     ${took}s, ${execs:-?} execs, last status: ${stats:-none}"
  if [ "$status" -ne 0 ]; then
    findings=$((findings + 1))
    echo "==== fuzz $t: FINDING (libFuzzer exit $status)"
    report "$out/$t.log"
    for a in "$artifacts"/crash-* "$artifacts"/timeout-* "$artifacts"/oom-* "$artifacts"/leak-*; do
      [ -f "$a" ] && show_input "$a" "$t"
    done
    summary+=("$t: finding after ${took}s (see $out/$t.log)")
  else
    summary+=("$t: ok, ${execs:-?} execs in ${took}s; ${stats:-}")
  fi
done
echo "==== fuzz summary"
printf '  %s\n' "${summary[@]}"
if [ "$findings" -ne 0 ]; then
  echo "fuzz: $findings finding(s)" >&2
  exit 1
fi
