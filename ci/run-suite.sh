#!/usr/bin/env bash
# The main job: install, build, run every case on OSMesa into results/ (results.json + images).
# Exit code is shadecheck's: 0 all good, 1 a case failed or a mutant survived, 2 bad input.
set -euo pipefail
cd "$(dirname "$0")/.."
ci/install-deps.sh
ci/build.sh
exec build/release/harness/shadecheck run cases --out results "$@"
