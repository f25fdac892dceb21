#!/usr/bin/python3
"""Error against grid spacing on log axes with the fitted slope.

usage: plot_convergence.py DATA.csv OUT.png TITLE
DATA.csv has a header row and columns h,error[,error2...]; each error column
is one line, labelled by its header, with its least-squares slope.
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    data, out, title = sys.argv[1], sys.argv[2], sys.argv[3]
    with open(data) as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], [[float(x) for x in r] for r in rows[1:]]
    h = [r[0] for r in rows]
    fig, ax = plt.subplots(figsize=(5, 4))
    for c in range(1, len(header)):
        e = [r[c] for r in rows]
        lh, le = [math.log(x) for x in h], [math.log(max(y, 1e-300)) for y in e]
        n = len(lh)
        mh, me = sum(lh) / n, sum(le) / n
        slope = sum((a - mh) * (b - me) for a, b in zip(lh, le)) / sum((a - mh) ** 2 for a in lh)
        ax.loglog(h, e, "o-", label=f"{header[c]} (slope {slope:.2f})")
    ref = [rows[0][1] * (x / h[0]) ** 2 for x in h]
    ax.loglog(h, ref, "k--", lw=0.8, label="second order")
    ax.set_xlabel(header[0])
    ax.set_ylabel("error")
    ax.set_title(title)
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main()
