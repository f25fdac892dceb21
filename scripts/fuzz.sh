#!/bin/bash
# Fuzzes the input readers (STL, OBJ, Plot3D, case files) with libFuzzer:
#   scripts/fuzz.sh [RUNS]      (default 1000000 executions per reader)
# Builds build-fuzz with clang, AddressSanitizer and UBSan, seeds each target
# with the regression inputs of tests/fuzz/<target>/ plus the shipped cases,
# and prints one line per target with its executions and outcome. A crash
# leaves its input as build-fuzz/crash-*; fix it and keep it under tests/fuzz.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-1000000}
source scripts/env.sh
scripts/setup.sh
if ! command -v clang++ > /dev/null; then
  if [ "$(id -u)" = 0 ]; then apt-get install -y clang; else echo "fuzz.sh needs clang: sudo apt-get install -y clang"; exit 2; fi
fi
if [ ! -f build-fuzz/build.ninja ]; then
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHIBMPM_FUZZ=ON \
    -DBUILD_TESTING=OFF -DHIBMPM_BUILD_BENCH=OFF
fi
ninja -C build-fuzz fuzz_stl fuzz_obj fuzz_plot3d fuzz_case_file
status=0
for t in stl obj plot3d case_file; do
  corpus=build-fuzz/corpus/$t
  mkdir -p "$corpus"
  [ -d tests/fuzz/$t ] && cp tests/fuzz/$t/* "$corpus"/ 2>/dev/null || true
  [ "$t" = case_file ] && cp cases/*.toml "$corpus"/
  log=build-fuzz/fuzz_$t.log
  if (cd build-fuzz && ASAN_OPTIONS=detect_leaks=1 ./fuzz/fuzz_$t -runs="$runs" -max_len=4096 -timeout=10 \
        -rss_limit_mb=2048 "corpus/$t") > "$log" 2>&1; then
    echo "fuzz_$t: $(grep -o 'Done [0-9]* runs' "$log" | tail -1), no crash"
  else
    echo "fuzz_$t: FAILED, see $log"; status=1
  fi
done
exit $status
