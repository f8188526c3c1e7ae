#!/usr/bin/env bash
# Builds and runs the fuzz targets and the test suite (GoogleTest through CTest).
set -euo pipefail
cd "$(dirname "$0")/.."
ci/install-deps.sh
# The fuzz targets first (a fixed count of inputs each, ASan + UBSan; docs/fuzzing.md), then the
# test suite, so that the suite's summary is the last word
ci/fuzz.sh
ci/build.sh
ctest --preset release -j "$(nproc)"
