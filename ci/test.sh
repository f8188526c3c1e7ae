#!/usr/bin/env bash
# Builds and runs the test suite (GoogleTest through CTest).
set -euo pipefail
cd "$(dirname "$0")/.."
ci/install-deps.sh
ci/build.sh
ctest --preset release -j "$(nproc)"
