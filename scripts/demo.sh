#!/usr/bin/env bash
# Quick start (a): install what is missing, build Release, run the default demo.
set -euo pipefail
source "$(dirname "$0")/env.sh"
"$HIBMPM_ROOT/scripts/setup.sh"
"$HIBMPM_ROOT/scripts/build.sh" "$HIBMPM_ROOT/build"
cd "$HIBMPM_ROOT"
ranks="${RANKS:-$(nproc)}"
# The ranks' output reaches the terminal through mpirun's pipes: ask for the bar explicitly.
progress=auto
if [ -t 2 ]; then progress=bar; fi
mpirun --oversubscribe -x HIBMPM_PROGRESS="$progress" -np "$ranks" build/bin/hibmpm run cases/demo.toml "$@"
/usr/bin/python3 tools/plot_series.py out/demo/series.csv out/demo/convergence.png pseudo_iteration residual divergence --log
echo "demo: results under out/demo/ (open out/demo/fields.pvd in ParaView; out/demo/convergence.png)"
