#!/usr/bin/env bash
# Installs dependencies, then runs three phases; any failure fails the whole run:
#   1. build (Release, warnings as errors) and the whole test suite;
#   2. the same tests built with AddressSanitizer + UndefinedBehaviorSanitizer (build-asan, GCC,
#      benchmarks off), where any sanitizer report stops the test that caused it;
#   3. the libFuzzer targets of fuzz/ built with clang (build-fuzz), each run for FUZZ_SECONDS
#      (default 10) from its committed seed corpus; a crash, sanitizer report, leak or hang fails.
# The time of each phase is printed at the end. docs/testing.md says how to fuzz longer.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="$(nproc)"
fuzz_seconds="${FUZZ_SECONDS:-10}"
times=()
phase_start=$SECONDS
end_phase() {
  times+=("$1: $((SECONDS - phase_start)) s")
  phase_start=$SECONDS
}
launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

bash scripts/install_deps.sh
end_phase "install"

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSLIVER_WERROR=ON "${launcher[@]}"
cmake --build build -j"$jobs"
end_phase "build"
ctest --test-dir build --output-on-failure -j"$jobs"
end_phase "tests"

# No Python module there: an ASan-instrumented extension needs the sanitizer runtime preloaded
# into the interpreter, and the module's code is the libraries' code the other tests already cover.
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DSLIVER_WERROR=ON -DSLIVER_SANITIZE=ON \
  -DSLIVER_BUILD_BENCH=OFF -DSLIVER_PYTHON=OFF "${launcher[@]}"
cmake --build build-asan -j"$jobs"
end_phase "sanitizer build"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir build-asan --output-on-failure -j"$jobs"
end_phase "sanitizer tests"

cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ -DSLIVER_FUZZ=ON \
  -DSLIVER_BUILD_TESTS=OFF -DSLIVER_BUILD_BENCH=OFF "${launcher[@]}"
cmake --build build-fuzz -j"$jobs" --target sliver_fuzzers
end_phase "fuzz build"
for source in fuzz/fuzz_*.cpp; do
  name="$(basename "$source" .cpp)"
  # New inputs go to a scratch corpus in the build tree; the committed seeds are only read.
  work="build-fuzz/corpus/$name"
  artifacts="build-fuzz/artifacts/$name"
  mkdir -p "$work" "$artifacts"
  log="build-fuzz/$name.log"
  if "build-fuzz/fuzz/$name" -max_total_time="$fuzz_seconds" -timeout=30 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$work" "fuzz/corpus/$name" > "$log" 2>&1; then
    echo "$name: $(grep -E '^Done' "$log")"
  else
    tail -n 100 "$log"
    echo "fuzzer $name failed; the input is in $artifacts/, the log in $log" >&2
    exit 1
  fi
done
end_phase "fuzzing"

printf 'phase times: %s\n' "$(IFS=';'; echo "${times[*]}")" | sed 's/;/, /g'
