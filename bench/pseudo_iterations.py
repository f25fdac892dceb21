#!/usr/bin/python3
"""Pseudo-iterations and wall time per physical step of the dual time stepping.

usage: bench/pseudo_iterations.py [--ranks N] [--steps S (10)] [--grids N,N,...] [--out DIR] [--single-grid]
                                  [--coarsest-iterations K (0: automatic)] [--tgv-results JSON | --no-tgv]

Runs, with build/bin/hibmpm, S physical steps of the lid-driven cube at
Re = 1000 (cases/cavity_re1000.toml made unsteady, dt = h on the lid speed,
so the convective CFL is 1 on every grid) on the given node counts (default
49^3, 97^3 and 193^3: the issue's 50^3 -> 200^3 at sizes the six-level
multigrid divides), and of the 64^3 Taylor-Green vortex at Re = 1600
(dt = 0.05, through its validation case, always with multigrid), and prints one
markdown row per run and a JSON object as the last line. The first step (a
BDF1 start from rest) is left out of the means; a second mean starts at step 5,
after the impulsive start. The coarsest multigrid level takes K pseudo iterations a
visit (solver.multigrid_coarsest_iterations): with beta fixed and dt = h, dt sqrt(beta)
falls far below the coarsest spacing on the finer grids, and one iteration there leaves
the smooth pressure modes to the cycles (docs/performance.md).
"""
import argparse
import csv
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(case, sets, out, ranks):
    cmd = ["mpirun", "--oversubscribe", "-np", str(ranks)] if ranks > 1 else []
    cmd += [os.path.join(ROOT, "build/bin/hibmpm"), "run", case, "--quiet", "--set", f'output.dir="{out}"']
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True)
    with open(os.path.join(out, "series.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    iters = [int(r["pseudo_iterations"]) for r in rows]
    return iters, summary["wall_s"] / max(1, summary["steps"])


def mean(values):
    return sum(values) / len(values) if values else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ranks", type=int, default=1)
    ap.add_argument("--steps", type=int, default=10)
    ap.add_argument("--out", default="out/bench_pseudo_iterations")
    ap.add_argument("--single-grid", action="store_true", help="the paper's single-grid iteration (no multigrid)")
    ap.add_argument("--grids", default="49,97,193", help="node counts per direction, comma-separated")
    ap.add_argument("--coarsest-iterations", type=int, default=0,
                    help="solver.multigrid_coarsest_iterations (0: chosen per step, the default; 1: one a visit)")
    ap.add_argument("--tgv-results", help="results.json of an earlier `hibmpm validate tgv_re1600 --full` to reuse")
    ap.add_argument("--no-tgv", action="store_true", help="the cavity runs only")
    a = ap.parse_args()
    levels = "1" if a.single_grid else "6"
    common = ["time.steady=false", f"time.max_steps={a.steps}", "time.end=1000", "solver.rel_tol=1e-3",
              "solver.div_tol=1e-4", "solver.max_pseudo_iterations=500", f"solver.multigrid_levels={levels}",
              f"solver.multigrid_coarsest_iterations={a.coarsest_iterations}",
              "output.field_every=0", "output.checkpoint_every=0"]
    results = {}
    print("| case | grid | dt | pseudo iterations per step (steps 2-S) | the same, steps 5-S | per step | "
          "wall per step (s) |")
    print("|---|---|---|---|---|---|---|")
    cavity = os.path.join(ROOT, "cases/cavity_re1000.toml")
    for n in (int(g) for g in a.grids.split(",")):
        dt = 1.0 / (n - 1)
        iters, wall = run(cavity, common + [f"grid.nodes=[{n},{n},{n}]", f"time.dt={dt}", "solver.beta=10"],
                          os.path.join(a.out, f"cavity_{n}"), a.ranks)
        # After the impulsive start (steps 1-4) the lid's layer is thinner than a cell; from step 5 on the
        # flow has developed enough for the count to stop depending on the grid (docs/performance.md).
        it, developed = mean(iters[1:]), mean(iters[4:])
        results[f"cavity_{n}"] = {"pseudo_iterations_per_step": it, "developed_pseudo_iterations_per_step": developed if iters[4:] else None,
                                  "per_step": iters, "wall_s_per_step": wall}
        print(f"| cavity Re = 1000 | {n}^3 | {dt:.4g} | {it:.1f} | {developed:.1f} | {' '.join(map(str, iters))} | "
              f"{wall:.2f} |", flush=True)
    if not a.no_tgv:
        results["tgv_64"] = taylor_green(a)
    print(json.dumps({"ranks": a.ranks, "multigrid_levels": int(levels),
                      "multigrid_coarsest_iterations": a.coarsest_iterations, "runs": results}))


def taylor_green(a):
    # The Taylor-Green vortex needs its initial field, which case files do not hold: its validation case runs it.
    tgv_json = a.tgv_results
    if not tgv_json:
        tgv_out = os.path.join(a.out, "tgv_64")
        cmd = ["mpirun", "--oversubscribe", "-np", str(a.ranks)] if a.ranks > 1 else []
        subprocess.run(cmd + [os.path.join(ROOT, "build/bin/hibmpm"), "validate", "tgv_re1600", "--full", "--out",
                              tgv_out], check=True)
        tgv_json = os.path.join(tgv_out, "results.json")
    with open(tgv_json) as f:
        rows = {r["metric"]: r["value"] for r in json.load(f)["cases"] if r["case"] == "tgv_re1600"}
    it, wall = rows["pseudo_iterations_per_step"], rows["wall_s_per_step"]
    print(f"| Taylor-Green Re = 1600 (multigrid) | 64^3 | 0.05 | {it:.1f} | | | {wall:.2f} |", flush=True)
    return {"pseudo_iterations_per_step": it, "wall_s_per_step": wall}


if __name__ == "__main__":
    sys.exit(main())
