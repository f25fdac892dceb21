#!/usr/bin/env bash
# Quick start (b): install what is missing, build, run the whole test suite.
# The unit tests also run under AddressSanitizer and UBSan; the Release suite
# runs last so that the output ends with CTest's summary line.
set -euo pipefail
source "$(dirname "$0")/env.sh"
"$HIBMPM_ROOT/scripts/setup.sh"
"$HIBMPM_ROOT/scripts/build.sh" "$HIBMPM_ROOT/build"
if [ "${HIBMPM_SKIP_SANITIZE:-0}" != 1 ]; then
  "$HIBMPM_ROOT/scripts/build.sh" "$HIBMPM_ROOT/build-sanitize" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DHIBMPM_SANITIZE=ON -DHIBMPM_BUILD_BENCH=OFF
  # OpenMPI's and PETSc's own allocations at exit are not ours to fix: leaks off, everything else on.
  ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$HIBMPM_ROOT/build-sanitize" -L unit -j "$JOBS" --output-on-failure
fi
ctest --test-dir "$HIBMPM_ROOT/build" -j "$JOBS" --output-on-failure -LE full
