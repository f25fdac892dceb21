#!/usr/bin/env bash
# Quick start (a): install what is missing, build Release, run the default demo.
set -euo pipefail
source "$(dirname "$0")/env.sh"
"$HIBMPM_ROOT/scripts/setup.sh"
"$HIBMPM_ROOT/scripts/build.sh" "$HIBMPM_ROOT/build"
cd "$HIBMPM_ROOT"
ranks="${RANKS:-$(nproc)}"
mpirun --oversubscribe -np "$ranks" build/bin/hibmpm run cases/demo.toml "$@"
echo "demo: results under out/demo/ (open out/demo/fields.pvd in ParaView)"
