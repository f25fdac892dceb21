#!/usr/bin/python3
"""Plot columns of a run's series.csv.

usage: plot_series.py SERIES.csv OUT.png X COLUMN [COLUMN...] [--log] [--ylim LO HI]
X is a column name (e.g. time or step); --log uses a logarithmic y axis.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    args = [a for a in sys.argv[1:] if a != "--log"]
    log = "--log" in sys.argv
    ylim = None
    if "--ylim" in args:
        at = args.index("--ylim")
        ylim = (float(args[at + 1]), float(args[at + 2]))
        del args[at:at + 3]
    series, out, xname, columns = args[0], args[1], args[2], args[3:]
    with open(series) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{series}: no rows to plot")
    fig, ax = plt.subplots(figsize=(6, 4))
    x = [float(r[xname]) for r in rows]
    for c in columns:
        ax.plot(x, [abs(float(r[c])) if log else float(r[c]) for r in rows], label=c)
    if log:
        ax.set_yscale("log")
    if ylim:
        ax.set_ylim(*ylim)
    ax.set_xlabel(xname)
    ax.grid(True, lw=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
