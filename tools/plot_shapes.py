#!/usr/bin/python3
"""Cross-sections of a body's surface at several times, each about its own centroid.

usage: plot_shapes.py OUT.png TITLE RUN/surface.pvd [--body NAME] [--count N] [--normal y]
                      [--unit mm] [--time-scale S] [--time-label LABEL] [--time-unit UNIT]

The run's surface.pvd lists every surface file (surfaces/NAME_STEP.vtp) with its time. Of
body NAME's files (default: all, for a run of one body), N (default 3) are drawn: the first,
the last and evenly spaced ones between. Each surface is cut by the plane through its vertex
centroid normal to --normal (default y: the x-z plane of a body falling along -z), and the
cut is drawn about the centroid, so the shapes lie on top of each other. Lengths in --unit
(m, mm or um); the legend gives LABEL = S * t UNIT (defaults "t", 1 and "s"; for a capsule
"shear rate t", the shear rate and "").
"""
import argparse
import os
import re
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import vtk  # noqa: E402
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402

AXES = {"x": 0, "y": 1, "z": 2}
UNITS = {"m": 1.0, "mm": 1e3, "um": 1e6}


def snapshots(pvd, body, count):
    """(time, path) of `count` of the body's surface files, first and last included."""
    root = ET.parse(pvd).getroot()
    base = os.path.dirname(pvd)
    mine = re.compile(re.escape(body) + r"_\d+\.vtp$" if body else r".*\.vtp$")
    files = [(float(d.get("timestep")), os.path.join(base, d.get("file")))
             for d in root.iter("DataSet") if mine.match(os.path.basename(d.get("file")))]
    if not files:
        raise SystemExit(f"plot_shapes.py: '{pvd}' lists no surface of body '{body}'")
    files.sort()
    if len(files) <= count:
        return files
    picks = sorted({round(k * (len(files) - 1) / (count - 1)) for k in range(count)})
    return [files[k] for k in picks]


def section(path, normal):
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    surface = reader.GetOutput()
    if surface.GetNumberOfPoints() == 0:
        raise SystemExit(f"plot_shapes.py: '{path}' holds no surface")
    points = vtk_to_numpy(surface.GetPoints().GetData())
    centre = points.mean(axis=0)
    plane = vtk.vtkPlane()
    plane.SetOrigin(*centre)
    n = [0.0, 0.0, 0.0]
    n[AXES[normal]] = 1.0
    plane.SetNormal(*n)
    cutter = vtk.vtkCutter()
    cutter.SetCutFunction(plane)
    cutter.SetInputData(surface)
    stripper = vtk.vtkStripper()
    stripper.SetInputConnection(cutter.GetOutputPort())
    stripper.Update()
    cut = stripper.GetOutput()
    xyz = vtk_to_numpy(cut.GetPoints().GetData()) - centre
    lines = []
    cells = cut.GetLines()
    cells.InitTraversal()
    ids = vtk.vtkIdList()
    while cells.GetNextCell(ids):
        lines.append([ids.GetId(i) for i in range(ids.GetNumberOfIds())])
    return xyz, lines


def main():
    ap = argparse.ArgumentParser(description="Cross-sections of a body's surface at several times.")
    ap.add_argument("out")
    ap.add_argument("title")
    ap.add_argument("pvd")
    ap.add_argument("--body", default="")
    ap.add_argument("--count", type=int, default=3)
    ap.add_argument("--normal", choices=sorted(AXES), default="y")
    ap.add_argument("--unit", choices=sorted(UNITS), default="mm")
    ap.add_argument("--time-scale", type=float, default=1.0)
    ap.add_argument("--time-label", default="t")
    ap.add_argument("--time-unit", default="s")
    a = ap.parse_args()
    if a.count < 2:
        raise SystemExit("plot_shapes.py: --count must be at least 2")
    h, v = [k for k in range(3) if k != AXES[a.normal]]
    scale = UNITS[a.unit]
    fig, ax = plt.subplots(figsize=(5, 5))
    for k, (t, path) in enumerate(snapshots(a.pvd, a.body, a.count)):
        xyz, lines = section(path, a.normal)
        label = f"{a.time_label} = {a.time_scale * t:.3g} {a.time_unit}".rstrip()
        for j, line in enumerate(lines):
            ax.plot(scale * xyz[line, h], scale * xyz[line, v], color=f"C{k}", label=label if j == 0 else None)
    names = "xyz"
    unit = "µm" if a.unit == "um" else a.unit
    ax.set_xlabel(f"{names[h]} - centroid ({unit})")
    ax.set_ylabel(f"{names[v]} - centroid ({unit})")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=3, fontsize="small")
    ax.set_title(a.title)
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)


if __name__ == "__main__":
    main()
