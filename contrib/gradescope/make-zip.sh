#!/usr/bin/env bash
# Makes autograder.zip for Gradescope: setup.sh and run_autograder at the root, the assignment as
# assignment.toml beside them, and this checkout's committed tree as shadecheck/.
#   contrib/gradescope/make-zip.sh ASSIGNMENT.toml [OUT.zip]
# The assignment's cases_dir must point into the tree: "shadecheck/cases" (or cases shipped
# beside it in the zip). Needs git and zip.
set -euo pipefail
assignment=${1:?usage: make-zip.sh ASSIGNMENT.toml [OUT.zip]}
out=$(realpath -m "${2:-autograder.zip}")
here=$(cd "$(dirname "$0")" && pwd)
top=$(git -C "$here" rev-parse --show-toplevel)
stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
cp "$here/setup.sh" "$here/run_autograder" "$stage/"
cp "$assignment" "$stage/assignment.toml"
mkdir "$stage/shadecheck"
git -C "$top" archive HEAD | tar -x -C "$stage/shadecheck"
(cd "$stage" && rm -f "$out" && zip -qr "$out" .)
echo "wrote $out"
