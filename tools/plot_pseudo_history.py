#!/usr/bin/python3
"""Plot a run's pseudo_history.csv (written with output.pseudo_history = true).

usage: plot_pseudo_history.py PSEUDO_HISTORY.csv OUT.png [--steps FIRST LAST]

Top: the three per-step convergence measures against the pseudo iterations done in the run
(light lines mark steps, dashed ones coupling sub-iterations). Bottom: pseudo iterations per
step, stacked by fluid solve. --steps limits both to steps FIRST..LAST.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402


def main():
    args = sys.argv[1:]
    span = None
    if "--steps" in args:
        at = args.index("--steps")
        span = (int(args[at + 1]), int(args[at + 2]))
        del args[at:at + 3]
    if len(args) != 2:
        sys.exit(__doc__)
    path, out = args
    with open(path) as f:
        rows = list(csv.DictReader(f))
    step_key = "step" if rows and "step" in rows[0] else "pseudo_iteration"
    if span:
        rows = [r for r in rows if span[0] <= int(float(r[step_key])) <= span[1]]
    if not rows:
        sys.exit(f"{path}: no rows to plot")

    unsteady = step_key == "step"
    if unsteady:
        fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6.5), gridspec_kw={"height_ratios": [2, 1]})
    else:  # a steady run is one solve: no per-step panel
        fig, top = plt.subplots(figsize=(8, 4.5))
    x, count = [], -1
    per_solve = {}  # (step, solve) -> pseudo iterations
    for r in rows:
        # iteration 0 of a solve is its initial iterate, not an iteration of its own
        if int(float(r["iteration"])) > 0 or count < 0:
            count += 1
        x.append(count)
        key = (int(float(r[step_key])), int(float(r["solve"])))
        per_solve[key] = int(float(r["iteration"]))
    for name, label in (("residual_rel", "momentum residual / first"), ("divergence", "divergence"),
                        ("update", "velocity update")):
        y = [float(r[name]) for r in rows]
        top.plot(x, [v if v > 0 else float("nan") for v in y], lw=0.8, label=label)
    if unsteady:
        for i in range(1, len(rows)):
            if int(float(rows[i]["iteration"])) == 0:
                new_step = rows[i][step_key] != rows[i - 1][step_key]
                top.axvline(x[i], color="0.85" if new_step else "0.6", lw=0.5, ls="-" if new_step else "--")
    top.set_yscale("log")
    top.set_xlabel("pseudo iterations in the run")
    top.grid(True, lw=0.3)
    top.legend(fontsize=8)

    if unsteady:
        plot_per_step(bottom, per_solve)
    fig.tight_layout()
    fig.savefig(out, dpi=130)


def plot_per_step(ax, per_solve):
    steps = sorted({k[0] for k in per_solve})
    solves = sorted({k[1] for k in per_solve})
    base = [0] * len(steps)
    for s in solves:
        h = [per_solve.get((st, s), 0) for st in steps]
        ax.bar(steps, h, bottom=base, width=0.9, label=f"solve {s}")
        base = [b + v for b, v in zip(base, h)]
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("step")
    ax.set_ylabel("pseudo iterations")
    if 1 < len(solves) <= 12:
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    elif len(solves) > 12:
        ax.set_title(f"colours: fluid solves 0 .. {len(solves) - 1} of a step", fontsize=8)
    ax.grid(True, lw=0.3, axis="y")


if __name__ == "__main__":
    main()
