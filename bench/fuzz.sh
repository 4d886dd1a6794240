#!/usr/bin/env bash
# Fuzzes the scene parser, the LAMMPS data/dump readers, the H5MD readers (state.h5, series.h5) and the explorer's HTTP server with libFuzzer (clang, with AddressSanitizer and
# UndefinedBehaviorSanitizer), SECONDS seconds each (default 300), from the shipped scenes and small data
# files and requests (bench/fuzz/corpus/). CI runs it for 20 s each (scripts/fuzz-short). Prints the executions and whether a crash was found (reproducers in build-fuzz/).
#   bench/fuzz.sh [SECONDS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-300}
"$root/scripts/setup" --fuzz
build="$root/build-fuzz"
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DBOOMING_SANITIZE=address,undefined -DBOOMING_BUILD_FUZZ=ON -DBOOMING_BUILD_TESTS=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link" > "$build.log"
cmake --build "$build" --target fuzz_scene fuzz_lammps_data fuzz_h5md fuzz_explore_server >> "$build.log"
status=0
# HDF5's own leaks on the files it refuses (tests/sanitizers/lsan.supp says which); ours are still reported.
export LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=0"
run() {  # run NAME CORPUS...
  local name=$1
  shift
  local work="$build/$name-corpus"
  mkdir -p "$work"
  cd "$build"
  if "$build/bench/$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 \
       -artifact_prefix="$build/$name-" "$work" "$@" > "$build/$name.log" 2>&1; then
    echo "$name: no crash in $seconds s, $(grep -o 'stat::number_of_executed_units: *[0-9]*' "$build/$name.log" | grep -o '[0-9]*$') inputs run, corpus $(ls "$work" | wc -l) inputs"
  else
    echo "$name: CRASH, see $build/$name.log and $build/$name-crash-* (or -oom-, -timeout-, -leak-); the report:"
    # What CI shows of it: the sanitizer's or libFuzzer's report and the reproducer's bytes (base64).
    grep -n -m1 -A40 -E '^==[0-9]+==|^INFO: libFuzzer: |^ERROR: libFuzzer|^SUMMARY|deadly signal|timeout after' \
      "$build/$name.log" | head -n 60 | sed 's/^/    /' || tail -n 40 "$build/$name.log" | sed 's/^/    /'
    for reproducer in $(ls -t "$build/$name"-crash-* "$build/$name"-oom-* "$build/$name"-timeout-* "$build/$name"-leak-* 2>/dev/null | head -n 3); do
      echo "    $(basename "$reproducer") (base64): $(head -c 2000 "$reproducer" | base64 -w0)"
    done
    status=1
  fi
}
run fuzz_scene "$root/assets/scenes"
run fuzz_lammps_data "$root/bench/fuzz/corpus/data"
run fuzz_h5md "$root/bench/fuzz/corpus/h5md"
run fuzz_explore_server "$root/bench/fuzz/corpus/server"
exit $status
