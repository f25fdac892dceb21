#!/usr/bin/python3
"""Stretch of an inflated sphere against pressure: analytic line and computed markers (paper Fig. 7).

usage: plot_inflation.py OUT.png ANALYTIC.csv LABEL=RUN.csv [LABEL=RUN.csv ...]
Every CSV has a header row and the columns pressure,lambda (pressure as p r0 / h0).
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MARKERS = ["^", "s", "o", "D", "v"]


def read(path):
    with open(path) as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    return [float(r[0]) for r in rows[1:]], [float(r[1]) for r in rows[1:]]


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    out, analytic, runs = sys.argv[1], sys.argv[2], sys.argv[3:]
    fig, ax = plt.subplots(figsize=(6, 4.4))
    p, lam = read(analytic)
    ax.plot(p, lam, "-k", lw=1.2, label="analytic thin sphere")
    for i, run in enumerate(runs):
        label, path = run.split("=", 1)
        p, lam = read(path)
        ax.plot(p, lam, MARKERS[i % len(MARKERS)], ms=5, mfc="none", label=label)
    ax.set_xlabel("p r0 / h0")
    ax.set_ylabel("stretch lambda = r / r0")
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=8)
    ax.set_title("inflating Mooney-Rivlin sphere (C1 = 40, C2 = 20)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main()
