#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
BUILD_DIR=${BUILD_DIR:-build}
# A fresh, complete configuration: no development subsets left in the cache.
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=${BUILD_TYPE:-RelWithDebInfo} \
  -UDYNAVOID_COMPONENTS -UDYNAVOID_SKIP_APPS -UDYNAVOID_SKIP_TESTS >/dev/null
cmake --build "$BUILD_DIR" -j "${JOBS:-$(nproc)}"
# Leftover shared-memory segments of killed Fast DDS processes would fill /dev/shm.
fastdds shm clean >/dev/null 2>&1 || true
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "${JOBS:-$(nproc)}" "$@"
