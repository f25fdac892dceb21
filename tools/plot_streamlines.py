#!/usr/bin/python3
"""Streamlines of the flow past a sphere in its mid-plane.

usage: plot_streamlines.py PLANE.csv OUT.png TITLE
PLANE.csv has the columns x/d, y/d, u/U, v/U at the nodes of a tensor-product (stretched
Cartesian) grid, rows ordered by y then x. The sphere of diameter 1 sits at the origin.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def resample(x, y, f, xu, yu):
    """Separable linear interpolation from the stretched tensor grid (x, y) to (xu, yu)."""
    rows = np.array([np.interp(xu, x, f[j]) for j in range(len(y))])
    return np.array([np.interp(yu, y, rows[:, i]) for i in range(len(xu))]).T


def main():
    data, out, title = sys.argv[1], sys.argv[2], sys.argv[3]
    with open(data) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{data}: no rows to plot")
    x = np.array(sorted({float(r["x/d"]) for r in rows}))
    y = np.array(sorted({float(r["y/d"]) for r in rows}))
    if len(x) * len(y) != len(rows):
        sys.exit(f"{data}: {len(rows)} rows are not a {len(x)} x {len(y)} tensor grid")
    u = np.array([float(r["u/U"]) for r in rows]).reshape(len(y), len(x))
    v = np.array([float(r["v/U"]) for r in rows]).reshape(len(y), len(x))
    xu = np.linspace(max(x[0], -1.5), min(x[-1], 3.5), 400)
    yu = np.linspace(max(y[0], -1.25), min(y[-1], 1.25), 200)
    uu, vu = resample(x, y, u, xu, yu), resample(x, y, v, xu, yu)
    inside = np.hypot(*np.meshgrid(xu, yu)) < 0.5
    uu[inside], vu[inside] = np.nan, np.nan
    fig, ax = plt.subplots(figsize=(8, 4))
    speed = np.hypot(uu, vu)
    ax.streamplot(xu, yu, uu, vu, density=2.0, color=speed, cmap="viridis", linewidth=0.7, arrowsize=0.6)
    ax.add_patch(plt.Circle((0.0, 0.0), 0.5, color="0.6"))
    ax.contour(xu, yu, uu, levels=[0.0], colors="r", linewidths=0.8)  # edge of the reversed flow
    ax.set_aspect("equal")
    ax.set_xlim(xu[0], xu[-1])
    ax.set_ylim(yu[0], yu[-1])
    ax.set_xlabel("x/d")
    ax.set_ylabel("y/d")
    ax.set_title(title, fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=150)


if __name__ == "__main__":
    main()
