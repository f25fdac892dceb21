#!/usr/bin/python3
"""Reads hibmpm VTK output back with VTK itself and checks it against expectations.

Usage: read_vtk.py DATA EXPECT_JSON

DATA is a .pvd, .pvts, .vtp or .vtu file. For a .pvd, EXPECT_JSON holds
  {"times": [...], "files": [...], "datasets": [dataset expectation per entry]}
and the collection is parsed with xml.etree; otherwise EXPECT_JSON is one
dataset expectation:
  {"points": n, "cells": n,
   "dimensions": [nx, ny, nz],          structured: node counts
   "axes": [[x...], [y...], [z...]],    structured: Cartesian node coordinates
   "pieces": n,                         .pvts: number of pieces, each also checked alone
   "cell_type": t,                      every cell is of VTK type t
   "connectivity": [[ids...], ...],     point ids of every cell
   "point_data": {name: array}, "cell_data": {name: array}}
where array is {"components": c, "linear": [[a0, ax, ay, az] per component]}
(values a0 + ax*x + ay*y + az*z at each point, or at each cell's centroid) or
{"components": c, "values": [...]} (flat; "nan", "inf", "-inf" as strings), or
{"components": c} alone (every value finite).
Exits 0 when everything matches, 1 with the list of mismatches otherwise.
"""
import json
import math
import os
import re
import sys
import xml.etree.ElementTree as ET

from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow
from vtkmodules.vtkIOXML import (vtkXMLPolyDataReader, vtkXMLPStructuredGridReader,
                                 vtkXMLStructuredGridReader, vtkXMLUnstructuredGridReader)

TOLERANCE = 1e-12
READERS = {".pvts": vtkXMLPStructuredGridReader, ".vts": vtkXMLStructuredGridReader,
           ".vtp": vtkXMLPolyDataReader, ".vtu": vtkXMLUnstructuredGridReader}
FLOAT64 = 11  # VTK_DOUBLE

errors = []


def fail(message):
    errors.append(message)


def close(actual, expected):
    if math.isnan(expected):
        return math.isnan(actual)
    if math.isinf(expected):
        return actual == expected
    return abs(actual - expected) <= TOLERANCE * max(1.0, abs(expected))


def read(path, extent=None):
    """The dataset in `path`; a structured piece is read over `extent` only
    (by default a reader fills the piece into an array of the whole extent)."""
    # VTK reports unreadable files and missing pieces through its output window
    # rather than by raising, so collect that text and treat any as a failure.
    log = vtkStringOutputWindow()
    vtkOutputWindow.SetInstance(log)
    reader = READERS[os.path.splitext(path)[1]]()
    reader.SetFileName(path)
    if extent is None:
        reader.Update()
    else:
        reader.UpdateInformation()
        reader.UpdateExtent(extent)
    if log.GetOutput().strip():
        fail(f"{path}: VTK reported: {log.GetOutput().strip()}")
    return reader.GetOutput()


def centroid(data, cell_id):
    ids = data.GetCell(cell_id).GetPointIds()
    n = ids.GetNumberOfIds()
    points = [data.GetPoint(ids.GetId(m)) for m in range(n)]
    return [sum(p[c] for p in points) / n for c in range(3)]


def check_arrays(path, kind, arrays, expected, count, location):
    names = sorted(arrays.GetArrayName(a) for a in range(arrays.GetNumberOfArrays()))
    if names != sorted(expected):
        fail(f"{path}: {kind} arrays {names}, expected {sorted(expected)}")
        return
    for name, spec in expected.items():
        array = arrays.GetArray(name)
        components = spec["components"]
        if array.GetNumberOfComponents() != components:
            fail(f"{path}: {kind} '{name}' has {array.GetNumberOfComponents()} components, expected {components}")
            continue
        if array.GetDataType() != FLOAT64:
            fail(f"{path}: {kind} '{name}' is of VTK type {array.GetDataType()}, expected Float64")
        if array.GetNumberOfTuples() != count:
            fail(f"{path}: {kind} '{name}' has {array.GetNumberOfTuples()} tuples, expected {count}")
            continue
        if "linear" not in spec and "values" not in spec:
            bad = [t for t in range(count) if not all(math.isfinite(v) for v in array.GetTuple(t))]
            if bad:
                fail(f"{path}: {kind} '{name}' tuple {bad[0]} is not finite: {array.GetTuple(bad[0])}")
            continue
        for t in range(count):
            actual = array.GetTuple(t)
            if "linear" in spec:
                x = location(t)
                wanted = [a[0] + a[1] * x[0] + a[2] * x[1] + a[3] * x[2] for a in spec["linear"]]
            else:
                wanted = [float(v) for v in spec["values"][t * components:(t + 1) * components]]
            if not all(close(a, w) for a, w in zip(actual, wanted)):
                fail(f"{path}: {kind} '{name}' tuple {t}: {actual}, expected {wanted}")
                break


def check_pieces(path, spec):
    """Checks every piece on its own: where pieces overlap, the merged dataset
    shows only one piece's values, so a wrong shared layer would go unseen."""
    root = ET.parse(path).getroot()
    pieces = root.findall("./PStructuredGrid/Piece")
    if len(pieces) != spec["pieces"]:
        fail(f"{path}: {len(pieces)} pieces, expected {spec['pieces']}")
    for piece in pieces:
        source = os.path.join(os.path.dirname(path), piece.get("Source"))
        if not os.path.isfile(source):
            fail(f"{path}: piece '{source}' does not exist")
            continue
        extent = [int(e) for e in piece.get("Extent").split()]
        with open(source, "rb") as f:
            header = f.read().split(b"<AppendedData")[0].decode()
        own = re.search(r'<Piece Extent="([^"]*)"', header)
        if not own or [int(e) for e in own.group(1).split()] != extent:
            fail(f"{source}: piece extent {own and own.group(1)}, the index says {extent}")
        data = read(source, extent)
        check_arrays(source, "point", data.GetPointData(), spec.get("point_data", {}), data.GetNumberOfPoints(),
                     data.GetPoint)


def check_dataset(path, spec):
    if "pieces" in spec:
        check_pieces(path, spec)
    data = read(path)
    if data.GetNumberOfPoints() != spec["points"]:
        fail(f"{path}: {data.GetNumberOfPoints()} points, expected {spec['points']}")
        return
    if data.GetNumberOfCells() != spec["cells"]:
        fail(f"{path}: {data.GetNumberOfCells()} cells, expected {spec['cells']}")
        return
    if "dimensions" in spec and list(data.GetDimensions()) != spec["dimensions"]:
        fail(f"{path}: dimensions {data.GetDimensions()}, expected {spec['dimensions']}")
        return
    if "axes" in spec:
        nx, ny, _ = spec["dimensions"]
        for p in range(data.GetNumberOfPoints()):
            ijk = (p % nx, p // nx % ny, p // (nx * ny))
            wanted = [spec["axes"][d][ijk[d]] for d in range(3)]
            if not all(close(a, w) for a, w in zip(data.GetPoint(p), wanted)):
                fail(f"{path}: point {ijk} at {data.GetPoint(p)}, expected {wanted}")
                break
    if "cell_type" in spec:
        types = {data.GetCellType(c) for c in range(data.GetNumberOfCells())}
        if types != {spec["cell_type"]}:
            fail(f"{path}: cell types {sorted(types)}, expected {spec['cell_type']}")
    if "connectivity" in spec:
        for c, wanted in enumerate(spec["connectivity"]):
            ids = data.GetCell(c).GetPointIds()
            actual = [ids.GetId(m) for m in range(ids.GetNumberOfIds())]
            if actual != wanted:
                fail(f"{path}: cell {c} has points {actual}, expected {wanted}")
                break
    check_arrays(path, "point", data.GetPointData(), spec.get("point_data", {}), data.GetNumberOfPoints(),
                 data.GetPoint)
    check_arrays(path, "cell", data.GetCellData(), spec.get("cell_data", {}), data.GetNumberOfCells(),
                 lambda c: centroid(data, c))


def check_collection(path, spec):
    root = ET.parse(path).getroot()
    if root.tag != "VTKFile" or root.get("type") != "Collection":
        fail(f"{path}: not a VTK collection")
        return
    entries = root.findall("./Collection/DataSet")
    times = [float(e.get("timestep")) for e in entries]
    files = [e.get("file") for e in entries]
    if times != spec["times"]:
        fail(f"{path}: times {times}, expected {spec['times']}")
    if files != spec["files"]:
        fail(f"{path}: files {files}, expected {spec['files']}")
        return
    for file, dataset in zip(files, spec["datasets"]):
        check_dataset(os.path.join(os.path.dirname(path), file), dataset)


def main():
    path, expect_path = sys.argv[1], sys.argv[2]
    with open(expect_path) as f:
        spec = json.load(f)
    if path.endswith(".pvd"):
        check_collection(path, spec)
    else:
        check_dataset(path, spec)
    for e in errors:
        print(f"read_vtk.py: {e}", file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
