#!/usr/bin/env bash
# The main job: install, build, and run every case on both backends and both targets:
# OSMesa (desktop GL) into results/osmesa/, EGL surfaceless (desktop GL) into results/egl-gl/,
# EGL with a GLES 3 context into results/egl-gles3/ and WebGL 2 in headless Chromium (ANGLE on
# SwiftShader, a GL independent of Mesa: docs/backends.md) into results/browser/ (results.json,
# junit.xml, report.html, images). Each run is recorded in the history, .shadecheck/history.db, labelled backend@commit.
# Exit code: the worst of the runs (0 all good, 1 a case failed or a mutant survived, 2 bad input).
set -uo pipefail
cd "$(dirname "$0")/.."
ci/install-deps.sh || exit 2
ci/build.sh || exit 2
bin=build/release/harness/shadecheck
rc=0
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
for run in "osmesa --backend osmesa" "egl-gl --backend egl --api gl" "egl-gles3 --backend egl --api gles3" \
           "browser --backend browser"; do
  set -- $run
  name=$1
  shift
  echo "== shadecheck run cases $* --out results/$name"
  "$bin" run cases "$@" --out "results/$name" --label "$name@$commit"
  r=$?
  [ "$r" -gt "$rc" ] && rc=$r
done
echo "== shadecheck history --last 8"
"$bin" history --last 8
exit "$rc"
