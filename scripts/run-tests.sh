#!/usr/bin/env bash
# The whole test suite: installs dependencies (and the npm glTF validator),
# builds, runs every test with ctest; then builds once more with AddressSanitizer and
# UndefinedBehaviorSanitizer and runs the suite again.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
# The Khronos glTF validator, for the test that checks our .glb files.
if command -v npm >/dev/null && [ ! -d build/node_modules/gltf-validator ]; then
  npm install --silent --no-audit --no-fund --prefix build gltf-validator@2.0.0-dev.3.10 >/dev/null
fi
# The Python module: a fresh virtual environment with the pinned build tools
# and test packages; the Release build finds nanobind there and builds the
# module beside the apps, and ctest runs tests/python against it.
python3 -m venv --clear build/python-venv
build/python-venv/bin/pip install -q --disable-pip-version-check -r tests/python/requirements.txt
scripts/build.sh build -DPython_EXECUTABLE="$PWD/build/python-venv/bin/python"
# `pip install .` once, into the same environment, reusing build/ (nothing
# is rebuilt, 3 s; docs/DESIGN.md has the measurements), then imported from
# outside the tree.
build/python-venv/bin/pip install -q --disable-pip-version-check --no-build-isolation --no-deps \
  -C build-dir=build .
(cd / && "$OLDPWD/build/python-venv/bin/python" -c \
  "import layout_embedding as le; assert 'site-packages' in le.__file__; print('installed layout_embedding', le.__version__)")
(cd build && ctest --output-on-failure -j "$(nproc)")
# -O1 -g1 instead of RelWithDebInfo's -O2 -g: about half the compile time
# under the sanitizers (libquad/src/quality.cpp 29.7 s -> 15.7 s), still with
# file and line in their reports. The whole sanitizer build and run: 27 min
# before, 11.6 min after (this script, 2 cores, release build up to date).
# Without the Python module: the interpreter is not built with the sanitizers.
scripts/build.sh build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLE_SANITIZE=ON -DLE_PYTHON=OFF \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
(cd build-sanitize && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j "$(nproc)")
