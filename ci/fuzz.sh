#!/usr/bin/env bash
# Builds the libFuzzer targets (preset "fuzz": clang, ASan + UBSan) and runs each for a fixed
# number of inputs from a seed corpus made of the library's own files. Any crash, leak,
# sanitizer report or timeout fails. More inputs by hand: SHADECHECK_FUZZ_RUNS=1000000 ci/fuzz.sh
# (docs/fuzzing.md). Crash inputs are left in build/fuzz/crashes/.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${SHADECHECK_FUZZ_RUNS:-20000}
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"
root=build/fuzz
mkdir -p "$root/crashes"
seed() {  # seed <target> <folders...> -- <names...>: the library's files of those names, copied
  local dir="$root/seeds/$1" folders=() expr=()
  shift
  while [ "$1" != "--" ]; do folders+=("$1"); shift; done
  shift
  for n in "$@"; do expr+=(${expr:+-o} -name "$n"); done
  rm -rf "$dir"
  mkdir -p "$dir"
  find "${folders[@]}" -type f -size -64k \( "${expr[@]}" \) -print0 |
    while IFS= read -r -d '' f; do cp "$f" "$dir/${f//\//_}"; done
}
seed fuzz_case_file cases -- '*.toml'
seed fuzz_obj cases/meshes -- '*.obj'
seed fuzz_submission tests/data/grading tests/data/corpus cases -- '*.js' '*.html' '*.vert' '*.frag'
seed fuzz_assignment tests/data/grading assignments -- '*.toml'
seed fuzz_profile tests/data/grading tests/data/profiles profiles docs/examples/profiles -- '*profile*.toml' 'webgl-guide.toml' 'icg.toml' 'learnopengl.toml'
seed fuzz_page_capture tests/data/pages/capture-seeds -- '*.json'
mkdir -p "$root/seeds/fuzz_reference_cache"  # no files: its inputs are edits of a payload it makes itself
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
targets=(fuzz_case_file fuzz_obj fuzz_submission fuzz_assignment fuzz_profile fuzz_reference_cache fuzz_page_capture)
for t in "${targets[@]}"; do
  corpus="$root/corpus/$t"
  mkdir -p "$corpus"
  echo "== $t: $runs inputs (seeds: $(ls "$root/seeds/$t" | wc -l) files)"
  start=$(date +%s)
  "$root/tests/fuzz/$t" -runs="$runs" -max_len=65536 -timeout=20 -rss_limit_mb=4096 -print_final_stats=1 \
    -artifact_prefix="$root/crashes/$t-" "$corpus" "$root/seeds/$t" 2>"$root/$t.log" || {
    tail -40 "$root/$t.log"
    echo "fuzz: $t FAILED (input in $root/crashes/)"
    exit 1
  }
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$root/$t.log" | tr '\n' ' '
  echo "($(($(date +%s) - start)) s, 0 crashes)"
done
echo "fuzz: ${#targets[@]} targets, $runs inputs each, 0 crashes"
