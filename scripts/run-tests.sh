#!/usr/bin/env bash
# The whole test suite: installs dependencies, builds, runs every test with
# ctest; then builds once more with AddressSanitizer and
# UndefinedBehaviorSanitizer and runs the suite again.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh build
(cd build && ctest --output-on-failure -j "$(nproc)")
scripts/build.sh build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLE_SANITIZE=ON
(cd build-sanitize && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j "$(nproc)")
