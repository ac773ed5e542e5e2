#!/usr/bin/env bash
# Set up, build and run every test: the README's command (b), and exactly what CI runs (.ci/run).
#   1. the Release build and every ctest test;
#   2. the whole test suite again, built with AddressSanitizer + UBSan (scripts/test-asan.sh:
#      gcc, -O1 -g1, every report fatal, LeakSanitizer with scripts/lsan.supp);
#   3. every libFuzzer target the fuzz build produces, its saved regressions replayed and then
#      CANDELA_FUZZ_SECONDS (60) of fuzzing from its seed corpus with libFuzzer's -seed=1, under
#      ASan + UBSan (scripts/fuzz.sh). A fixed seed does not make two runs equal (libFuzzer
#      weighs inputs by how long they ran), so CI may find what no earlier run did: it then
#      fails and prints the reproducer, as the issue asked; other seeds: FUZZ_SEED.
# Every step runs even when an earlier one failed; the script fails when any did. Each prints its
# time (docs/fuzzing.md "CI step times" has the measured ones). CANDELA_SANITIZERS=0 leaves step 2
# out for a quicker run by hand; CI (.ci/run) and the README's command run all three.
set -uo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-fuzz.sh || exit 1  # scripts/setup.sh, then clang and its sanitizer runtimes
status=0
start=$(date +%s)
if cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null &&
   cmake --build build -j"$(nproc)" &&
   ctest --test-dir build --output-on-failure -j"$(nproc)"; then
  echo "==== test.sh: tests ok, $(($(date +%s) - start)) s"
else
  echo "==== test.sh: tests FAILED, $(($(date +%s) - start)) s"
  status=1
fi
if [ "${CANDELA_SANITIZERS:-1}" != 0 ]; then
  start=$(date +%s)
  if bash scripts/test-asan.sh; then
    echo "==== test.sh: sanitizers ok, $(($(date +%s) - start)) s"
  else
    echo "==== test.sh: sanitizers FAILED, $(($(date +%s) - start)) s"
    status=1
  fi
fi
start=$(date +%s)
if bash scripts/fuzz.sh "${CANDELA_FUZZ_SECONDS:-60}"; then
  echo "==== test.sh: fuzz ok, $(($(date +%s) - start)) s"
else
  echo "==== test.sh: fuzz FAILED, $(($(date +%s) - start)) s"
  status=1
fi
exit $status
