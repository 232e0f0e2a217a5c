#!/bin/sh
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (float-cast-overflow
# included), built with clang, then each libFuzzer harness of tests/fuzz/ for a fixed time
# (RELUME_FUZZ_SECONDS, default 30). Any sanitizer report fails the test that caused it. The build tree
# is build-sanitize/; docs/TESTING.md has the commands for long fuzzing runs.
set -eu
cd "$(dirname "$0")/.."
# CI-only packages (a user's install needs neither): clang and its sanitizer and libFuzzer runtimes.
run() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }
DEBIAN_FRONTEND=noninteractive run apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev >/dev/null
seconds=${RELUME_FUZZ_SECONDS:-30}
# -O1 with line tables: the sanitizers' usual trade (readable reports, a build a third faster than -O2 -g).
cmake -S . -B build-sanitize -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Sanitize \
  "-DCMAKE_CXX_FLAGS_SANITIZE=-O1 -gline-tables-only" -DRELUME_SANITIZE=ON -DRELUME_FUZZ=ON \
  -DRELUME_WERROR=ON "-DRELUME_FUZZ_SECONDS=$seconds"
cmake --build build-sanitize
# Leaks count too; the suppressions name the one leak inside a Debian library (OpenImageIO, see the file).
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=0:detect_stack_use_after_return=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$(pwd)/tests/sanitize/lsan.supp:print_suppressions=0"
ctest --test-dir build-sanitize --output-on-failure -j2 -LE fuzz
ctest --test-dir build-sanitize --output-on-failure -L fuzz
