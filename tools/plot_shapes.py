#!/usr/bin/python3
"""Cross-sections of a body's surface at several times, each about its own centroid.

usage: plot_shapes.py OUT.png TITLE LABEL=SURFACE.vtp [LABEL=SURFACE.vtp ...] [--normal y]

Each SURFACE.vtp is one of a run's surfaces/<name>_<step>.vtp. The surface is cut by the plane
through its vertex centroid normal to --normal (default y: the x-z plane of a body falling
along -z), and the cut is drawn about the centroid, so the shapes lie on top of each other.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import vtk  # noqa: E402
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402

AXES = {"x": 0, "y": 1, "z": 2}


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
    args = sys.argv[1:]
    normal = "y"
    if "--normal" in args:
        i = args.index("--normal")
        normal = args[i + 1]
        del args[i:i + 2]
    if len(args) < 3 or normal not in AXES:
        raise SystemExit(__doc__)
    out, title, shapes = args[0], args[1], args[2:]
    h, v = [a for a in range(3) if a != AXES[normal]]
    fig, ax = plt.subplots(figsize=(5, 5))
    for k, item in enumerate(shapes):
        label, path = item.split("=", 1)
        xyz, lines = section(path, normal)
        for j, line in enumerate(lines):
            ax.plot(1e3 * xyz[line, h], 1e3 * xyz[line, v], color=f"C{k}", label=label if j == 0 else None)
    names = "xyz"
    ax.set_xlabel(f"{names[h]} - centroid (mm)")
    ax.set_ylabel(f"{names[v]} - centroid (mm)")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main()
