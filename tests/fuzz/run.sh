#!/usr/bin/env bash
# Builds the libFuzzer programs with clang (in build-fuzz/) and runs each on a copy of its corpus
# for a fixed number of inputs from a fixed seed, so a run is reproducible: the same inputs on
# every machine. Usage: tests/fuzz/run.sh [RUNS_SCALE] (default 1; 10 runs ten times as many).
# New inputs that grow coverage stay in build-fuzz/corpus/<target>/; a finding stops the run with
# its reproducer (crash-*) in build-fuzz/ — add it to tests/fuzz/corpus/<target>/ once fixed.
set -euo pipefail
cd "$(dirname "$0")/../.."
scale=${1:-1}
dir=build-fuzz
command -v clang++ > /dev/null || { echo "fuzz: clang++ is not installed, nothing to do"; exit 0; }
# ccache, where installed, makes a rebuild after a small change quick; the build works without it.
launcher=()
command -v ccache > /dev/null &&
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
CC=clang CXX=clang++ cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCFSWARM_FUZZ=ON \
  -DCFSWARM_WERROR=OFF ${launcher[@]+"${launcher[@]}"} > "$dir.cmake.log" 2>&1 || { cat "$dir.cmake.log"; exit 1; }
targets=(scenario octomap log dds_command)
cmake --build "$dir" -j"$(nproc)" --target "${targets[@]/#/fuzz_}"
# Inputs per target at scale 1 (.ci/run's budget): 10, 5, 6 and under 1 s on a 2-core machine at
# load 5; scale 10 took 447, 409, 243 and 41 s at load 10.
declare -A runs=([scenario]=1500 [octomap]=20000 [log]=20000 [dds_command]=100000)
export CFSWARM_DATA_DIR=$PWD
for t in "${targets[@]}"; do
  mkdir -p "$dir/corpus/$t"
  cp -n tests/fuzz/corpus/"$t"/* "$dir/corpus/$t/" 2> /dev/null || true
  n=$((runs[$t] * scale))
  echo "== fuzz_$t: $n inputs, seed 1"
  status=0
  (cd "$dir" && ASAN_OPTIONS=detect_leaks=1 "./tests/fuzz/fuzz_$t" -seed=1 -runs="$n" \
     -max_len=4096 -rss_limit_mb=2048 -timeout=20 -print_final_stats=1 "corpus/$t") \
    > "$dir/fuzz_$t.log" 2>&1 || status=$?
  grep -E "^#[0-9]+ +DONE|stat::number_of_executed_units|stat::peak_rss_mb" "$dir/fuzz_$t.log" || true
  if [ "$status" -ne 0 ]; then
    tail -40 "$dir/fuzz_$t.log"
    echo "fuzz_$t: a finding (exit $status); its input is $dir/crash-* or $dir/timeout-*"
    exit 1
  fi
done
