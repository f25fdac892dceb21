#!/usr/bin/python3
"""Settling speed of a body against time, with an experimental record if one is given.

usage: plot_settling.py SERIES.csv OUT.png [--body NAME] [--experiment CSV] [--title TEXT]

SERIES.csv is a run's series.csv; the speed is -NAME.vz (the body falls along -z).
CSV is a ten Cate et al. (2002) record of ../shared/reference/tencate2002 (columns
t_s, u_m_per_s, downward negative); a missing file is reported and skipped.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def columns(path, names):
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return [[float(r[n]) for r in rows] for n in names]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("series")
    ap.add_argument("out")
    ap.add_argument("--body", default="sphere")
    ap.add_argument("--experiment")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    t, vz = columns(a.series, ["time", f"{a.body}.vz"])
    if not t:
        sys.exit(f"{a.series}: no rows to plot")
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot([0.0] + t, [0.0] + [-v for v in vz], label="hibmpm")
    if a.experiment and os.path.exists(a.experiment):
        te, ue = columns(a.experiment, ["t_s", "u_m_per_s"])
        ax.plot(te, [-u for u in ue], "o", ms=3, mfc="none", label="ten Cate et al. (2002), experiment")
    elif a.experiment:
        print(f"plot_settling.py: {a.experiment} not found; plotting the run alone", file=sys.stderr)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("settling speed (m/s)")
    ax.set_title(a.title)
    ax.grid(True, lw=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)


if __name__ == "__main__":
    sys.exit(main())
