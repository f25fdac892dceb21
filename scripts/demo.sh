#!/usr/bin/env bash
# Quick start (a): install what is missing, build Release, run the default demo: a rigid sphere
# settling in a closed tank of silicone oil (ten Cate et al. 2002, experiment E4, Re = 31.9) on a
# coarse grid, strongly coupled FSI, a few minutes on 2 cores. Extra arguments go to `hibmpm run`.
set -euo pipefail
source "$(dirname "$0")/env.sh"
"$HIBMPM_ROOT/scripts/setup.sh"
"$HIBMPM_ROOT/scripts/build.sh" "$HIBMPM_ROOT/build"
cd "$HIBMPM_ROOT"
ranks="${RANKS:-$CORES}"
out=out/demo
# The ranks' output reaches the terminal through mpirun's pipes: ask for the bar explicitly.
progress=auto
if [ -t 2 ]; then progress=bar; fi
# The shipped case on its coarsest sensible grid: 25 x 25 x 69 nodes (3.1 mm across the band
# around the axis, d/h 4.9), a 1000-triangle sphere, the case's dt = 0.02 s. It settles about
# 15 % too slowly there (docs/validation.md); `hibmpm validate tencate_E4` runs the finer grids.
mpirun --oversubscribe -x HIBMPM_PROGRESS="$progress" -np "$ranks" build/bin/hibmpm run cases/tencate_E4.toml \
  --out "$out" --set 'case.name="demo"' --set 'grid.nodes=[25,25,69]' --set body[0].triangles=1000 "$@"
experiment="${HIBMPM_SHARED_DIR:-$HIBMPM_ROOT/../shared}/reference/tencate2002/tencate2002_E4_Re31.9_exp_velocity.csv"
/usr/bin/python3 tools/plot_settling.py "$out/series.csv" "$out/velocity.png" --experiment "$experiment" \
  --title "demo: ten Cate E4 (Re = 31.9), 25 x 25 x 69"
echo "demo: results under $out/ (settling speed: $out/velocity.png; ParaView: $out/fields.pvd and $out/surface.pvd)"
