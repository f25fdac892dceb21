#!/usr/bin/env bash
# Configures and builds one build folder: build.sh [DIR] [extra cmake args...]
set -euo pipefail
source "$(dirname "$0")/env.sh"
dir="${1:-$HIBMPM_ROOT/build}"
shift || true
cmake -S "$HIBMPM_ROOT" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
ninja -C "$dir" -j "$JOBS"
