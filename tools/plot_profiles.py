#!/usr/bin/python3
"""Velocity profiles of hibmpm (lines) against reference data (points).

usage: plot_profiles.py OUT.png TITLE PANEL [PANEL ...]
PANEL: --panel COMPUTED.csv [--ref REFERENCE.csv] [--ylabel TEXT] [--title TEXT] [--vertical]

COMPUTED.csv has a header row and columns coord,value[,value2...]: each value
column is one line labelled by its header. REFERENCE.csv has the same layout;
each value column is drawn as markers. The x axis is the coordinate (header of
the first column); with --vertical the coordinate goes on the vertical axis
(the usual way of showing u along the vertical centreline of a cavity).
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    header, data = rows[0], [[float(x) for x in r] for r in rows[1:]]
    cols = [[r[c] for r in data] for c in range(len(header))]
    return header, cols


def parse_panels(args):
    panels = []
    i = 0
    while i < len(args):
        a = args[i]
        if a == "--panel":
            panels.append({"computed": args[i + 1], "ref": None, "ylabel": "velocity", "title": "",
                           "vertical": False})
            i += 2
        elif a in ("--ref", "--ylabel", "--title"):
            if not panels:
                sys.exit(f"plot_profiles.py: {a} before --panel")
            panels[-1][a[2:]] = args[i + 1]
            i += 2
        elif a == "--vertical":
            if not panels:
                sys.exit("plot_profiles.py: --vertical before --panel")
            panels[-1]["vertical"] = True
            i += 1
        else:
            sys.exit(f"plot_profiles.py: unknown argument {a}")
    return panels


def main():
    if len(sys.argv) < 5:
        sys.exit(__doc__)
    out, title = sys.argv[1], sys.argv[2]
    panels = parse_panels(sys.argv[3:])
    fig, axes = plt.subplots(1, len(panels), figsize=(4.6 * len(panels), 4.4), squeeze=False)
    for ax, p in zip(axes[0], panels):
        header, cols = read(p["computed"])

        def draw(xs, ys, *a, **k):
            if p["vertical"]:
                ax.plot(ys, xs, *a, **k)
            else:
                ax.plot(xs, ys, *a, **k)

        for c in range(1, len(header)):
            draw(cols[0], cols[c], "-", lw=1.2, label=header[c])
        if p["ref"]:
            rh, rc = read(p["ref"])
            for c in range(1, len(rh)):
                draw(rc[0], rc[c], "o", ms=4, mfc="none", mec="k", label=rh[c])
        xl, yl = header[0], p["ylabel"]
        ax.set_xlabel(yl if p["vertical"] else xl)
        ax.set_ylabel(xl if p["vertical"] else yl)
        if p["title"]:
            ax.set_title(p["title"], fontsize=10)
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main()
