#!/usr/bin/python3
"""Time to solution of the steady lid-driven cube at Re = 1000: hibmpm against OpenFOAM's icoFoam.

usage: bench/openfoam_cavity.py [--n 64] [--ranks 2] [--repeats 5] [--out DIR] [--no-install]

Both codes solve the unit cube with the lid y = 1 moving at u = 1, nu = 1e-3, on
n cells per direction (hibmpm: n + 1 nodes, the grid of the cavity_re1000
validation row, tanh-clustered at the walls; OpenFOAM: n^3 uniform hexahedra).

hibmpm: `hibmpm validate cavity_re1000 --full` (65^3 nodes; steady pseudo
iterations to the row's tolerance), timed as a whole command; its max_err
against Albensoeder & Kuhlmann (2005) comes from results.json.

OpenFOAM v1912 (Debian package `openfoam`, installed here if icoFoam is
missing; a benchmark tool only, never a dependency of hibmpm): icoFoam, PISO
with 2 correctors, GAMG for the pressure, Gauss linear, Euler, a fixed step at
Courant 0.5 on the lid speed, started from rest and stopped by runTimeControl
when max|dU/dt| < 1e-4 over the cells. Only the icoFoam command is timed (not
blockMesh or decomposePar). Its max_err is measured in the same way as
hibmpm's: centreline profiles (cell values averaged onto the centre planes,
plus the wall values), cubic interpolation to the reference stations.

The runs alternate (hibmpm, OpenFOAM, hibmpm, ...) so that both see the same
host load. Prints a markdown table, a JSON object, and `ratio=<median hibmpm
wall / median OpenFOAM wall>` as the last line.
"""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.environ.get("HIBMPM_SHARED_DIR", os.path.join(os.path.dirname(ROOT), "shared"))
REF_DIR = os.path.join(SHARED, "reference", "lid_cavity_3d")
HEADER = "FoamFile\n{\n    version 2.0;\n    format ascii;\n    class %s;\n    object %s;\n}\n"


def ensure_openfoam(install):
    if shutil.which("icoFoam"):
        return
    if not install:
        sys.exit("openfoam_cavity.py: icoFoam not found (Debian package `openfoam`); run without --no-install")
    sudo = [] if os.geteuid() == 0 else ["sudo"]
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    if subprocess.run(sudo + ["apt-get", "install", "-y", "openfoam"], env=env).returncode != 0:
        subprocess.run(sudo + ["apt-get", "update"], env=env, check=True)
        subprocess.run(sudo + ["apt-get", "install", "-y", "openfoam"], env=env, check=True)


def write(path, cls, obj, body):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(HEADER % (cls, obj) + body)


def write_case(case, n, ranks, end_time):
    dt = 0.5 / n  # Courant 0.5 on the lid speed 1 and the cell size 1/n
    write(f"{case}/system/blockMeshDict", "dictionary", "blockMeshDict", f"""
convertToMeters 1;
vertices ((0 0 0) (1 0 0) (1 1 0) (0 1 0) (0 0 1) (1 0 1) (1 1 1) (0 1 1));
blocks (hex (0 1 2 3 4 5 6 7) ({n} {n} {n}) simpleGrading (1 1 1));
boundary
(
    movingWall {{ type wall; faces ((3 7 6 2)); }}
    fixedWalls {{ type wall; faces ((0 4 7 3) (2 6 5 1) (1 5 4 0) (0 3 2 1) (4 5 6 7)); }}
);
""")
    write(f"{case}/system/controlDict", "dictionary", "controlDict", f"""
application icoFoam;
startFrom startTime;
startTime 0;
stopAt endTime;
endTime {end_time};
deltaT {dt!r};
writeControl runTime;
writeInterval {end_time};
purgeWrite 0;
writeFormat ascii;
writePrecision 10;
writeCompression off;
timeFormat general;
timePrecision 8;
runTimeModifiable false;
functions
{{
    dUdt {{ type ddt; libs ("libfieldFunctionObjects.so"); field U;
            executeControl timeStep; writeControl none; }}
    dUdtMax {{ type fieldMinMax; libs ("libfieldFunctionObjects.so"); fields (ddt(U)); mode magnitude;
               executeControl timeStep; writeControl timeStep; log false; }}
    steady
    {{
        type runTimeControl; libs ("libutilityFunctionObjects.so");
        conditions
        {{
            dUdtBelow {{ type minMax; functionObject dUdtMax; fields (max(mag(ddt(U)))); value 1e-4; mode minimum; }}
        }}
    }}
}}
""")
    write(f"{case}/system/fvSchemes", "dictionary", "fvSchemes", """
ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes { default none; div(phi,U) Gauss linear; }
laplacianSchemes { default Gauss linear orthogonal; }
interpolationSchemes { default linear; }
snGradSchemes { default orthogonal; }
""")
    write(f"{case}/system/fvSolution", "dictionary", "fvSolution", """
solvers
{
    p { solver GAMG; smoother GaussSeidel; tolerance 1e-06; relTol 0.05; }
    pFinal { $p; relTol 0; }
    U { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-05; relTol 0; }
}
PISO { nCorrectors 2; nNonOrthogonalCorrectors 0; pRefCell 0; pRefValue 0; }
""")
    write(f"{case}/system/decomposeParDict", "dictionary", "decomposeParDict", f"""
numberOfSubdomains {ranks};
method simple;
coeffs {{ n (1 1 {ranks}); }}
""")
    write(f"{case}/constant/transportProperties", "dictionary", "transportProperties", "nu [0 2 -1 0 0 0 0] 1e-3;\n")
    write(f"{case}/0/U", "volVectorField", "U", """
dimensions [0 1 -1 0 0 0 0];
internalField uniform (0 0 0);
boundaryField
{
    movingWall { type fixedValue; value uniform (1 0 0); }
    fixedWalls { type noSlip; }
}
""")
    write(f"{case}/0/p", "volScalarField", "p", """
dimensions [0 2 -2 0 0 0 0];
internalField uniform 0;
boundaryField
{
    movingWall { type zeroGradient; }
    fixedWalls { type zeroGradient; }
}
""")
    return dt


def run_logged(cmd, cwd, log):
    # Debian's OpenFOAM finds its etc/ files through WM_PROJECT_DIR.
    env = dict(os.environ)
    env.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")
    env.setdefault("OMP_NUM_THREADS", "1")
    if os.geteuid() == 0:  # OpenMPI refuses root unless told (containers, CI), as scripts/env.sh does
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    with open(log, "w") as f:
        r = subprocess.run(cmd, cwd=cwd, stdout=f, stderr=subprocess.STDOUT, env=env)
    if r.returncode != 0:
        sys.exit(f"openfoam_cavity.py: `{' '.join(cmd)}` failed (rc {r.returncode}); see {log}")


def mpi(ranks):
    return ["mpirun", "--oversubscribe", "-np", str(ranks)] if ranks > 1 else []


def run_openfoam(case, ranks, log):
    """Runs icoFoam from the prepared (and, for several ranks, decomposed) case; returns (wall, t_end, steps)."""
    for d in os.listdir(case):
        if re.fullmatch(r"[0-9.e+-]+", d) and d != "0":
            shutil.rmtree(os.path.join(case, d))
    for p in range(ranks if ranks > 1 else 0):
        proc = os.path.join(case, f"processor{p}")
        for d in os.listdir(proc):
            if re.fullmatch(r"[0-9.e+-]+", d) and d != "0":
                shutil.rmtree(os.path.join(proc, d))
    t0 = time.perf_counter()
    run_logged(mpi(ranks) + ["icoFoam"] + (["-parallel"] if ranks > 1 else []), case, log)
    wall = time.perf_counter() - t0
    times = re.findall(r"^Time = (\S+)$", open(log).read(), re.M)
    return wall, float(times[-1]), len(times)


def read_openfoam_u(case, n, ranks):
    if ranks > 1:
        run_logged(["reconstructPar", "-latestTime", "-fields", "(U)"], case, os.path.join(case, "log.reconstructPar"))
    latest = max((d for d in os.listdir(case) if re.fullmatch(r"[0-9.e+-]+", d)), key=float)
    text = open(os.path.join(case, latest, "U")).read()
    body = text[text.index("internalField"):]
    count = int(re.search(r"List<vector>\s*(\d+)", body).group(1))
    start = body.index("(", body.index(str(count))) + 1
    u = np.array([v.split() for v in re.findall(r"\(([^()]*)\)", body[start:])[:count]], dtype=float)
    return float(latest), u.reshape(n, n, n, 3)  # [k][j][i]: blockMesh numbers x fastest


def lagrange_cubic(x, f, xq):
    """Cubic through the four nearest points (as hibmpm's verification::interpolate_cubic)."""
    x, f = np.asarray(x), np.asarray(f)
    i = int(np.clip(np.searchsorted(x, xq) - 2, 0, len(x) - 4))
    xs, fs = x[i:i + 4], f[i:i + 4]
    out = 0.0
    for a in range(4):
        w = 1.0
        for b in range(4):
            if b != a:
                w *= (xq - xs[b]) / (xs[a] - xs[b])
        out += w * fs[a]
    return out


def read_reference(name, coord_col, value_col, a, b, c):
    path = os.path.join(REF_DIR, name)
    rows = [l for l in open(path) if not l.startswith("#") and l.strip()]
    head = rows[0].strip().split(",")
    ic, iv = head.index(coord_col), head.index(value_col)
    data = [r.strip().split(",") for r in rows[1:]]
    return [a + b * float(r[ic]) for r in data], [c * float(r[iv]) for r in data]


def openfoam_max_err(u, n):
    """Largest deviation of the centreline profiles from Albensoeder & Kuhlmann (mapped as app/validation/cavity.cpp)."""
    m = n // 2
    centres = (np.arange(n) + 0.5) / n
    # u(y) on x = z = 1/2: mean of the four cell columns around the centre line, plus the walls.
    uy = u[m - 1:m + 1, :, m - 1:m + 1, 0].mean(axis=(0, 2))
    y = np.concatenate(([0.0], centres, [1.0]))
    uy = np.concatenate(([0.0], uy, [1.0]))
    vx = u[m - 1:m + 1, m - 1:m + 1, :, 1].mean(axis=(0, 1))
    x = np.concatenate(([0.0], centres, [1.0]))
    vx = np.concatenate(([0.0], vx, [0.0]))
    ru = read_reference("AlbensoederKuhlmann2005_Re1000_Table5_v_along_x.csv", "x", "v_cube_rigid", 0.5, -1.0, 1.0)
    rv = read_reference("AlbensoederKuhlmann2005_Re1000_Table6_u_along_y.csv", "y", "u_cube_rigid", 0.5, 1.0, -1.0)
    order = np.argsort(ru[0])
    eu = max(abs(lagrange_cubic(y, uy, ru[0][i]) - ru[1][i]) for i in order)
    ev = max(abs(lagrange_cubic(x, vx, xq) - fq) for xq, fq in zip(*rv))
    return max(eu, ev), eu, ev


def run_hibmpm(out, ranks, log):
    if os.path.isdir(out):
        shutil.rmtree(out)
    t0 = time.perf_counter()
    run_logged(mpi(ranks) + [os.path.join(ROOT, "build/bin/hibmpm"), "validate", "cavity_re1000", "--full", "--out", out],
               ROOT, log)
    wall = time.perf_counter() - t0
    with open(os.path.join(out, "results.json")) as f:
        rows = {r["metric"]: r for r in json.load(f)["cases"] if r["case"] == "cavity_re1000"}
    return wall, rows["max_err"]["value"]


def stats(xs):
    return {"median": statistics.median(xs), "min": min(xs), "max": max(xs), "runs": xs}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=64, help="cells per direction (hibmpm's row is fixed at 65^3 nodes)")
    ap.add_argument("--ranks", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--end-time", type=float, default=400.0, help="icoFoam's stop if it never gets steady")
    ap.add_argument("--out", default=os.path.join(ROOT, "out/bench_openfoam_cavity"))
    ap.add_argument("--no-install", action="store_true")
    ap.add_argument("--openfoam-only", action="store_true", help="skip the hibmpm runs (for a first look)")
    a = ap.parse_args()
    if a.n % 2:
        sys.exit("openfoam_cavity.py: --n must be even (the centre planes are cell faces)")
    ensure_openfoam(not a.no_install)
    os.makedirs(a.out, exist_ok=True)
    case = os.path.join(a.out, "icoFoam")
    if os.path.isdir(case):
        shutil.rmtree(case)
    dt = write_case(case, a.n, a.ranks, a.end_time)
    run_logged(["blockMesh"], case, os.path.join(case, "log.blockMesh"))
    if a.ranks > 1:
        run_logged(["decomposePar", "-force"], case, os.path.join(case, "log.decomposePar"))
    hib, foam = [], []
    hib_err = foam_t = foam_steps = None
    for rep in range(a.repeats):
        if not a.openfoam_only:
            w, hib_err = run_hibmpm(os.path.join(a.out, "hibmpm"), a.ranks, os.path.join(a.out, f"hibmpm_{rep}.log"))
            hib.append(w)
            print(f"run {rep + 1}: hibmpm {w:.1f} s (max_err {hib_err:.4f})", flush=True)
        w, foam_t, foam_steps = run_openfoam(case, a.ranks, os.path.join(a.out, f"icoFoam_{rep}.log"))
        foam.append(w)
        print(f"run {rep + 1}: icoFoam {w:.1f} s (t = {foam_t:g}, {foam_steps} steps)", flush=True)
    t_written, u = read_openfoam_u(case, a.n, a.ranks)
    foam_err = openfoam_max_err(u, a.n)
    steady = foam_t < a.end_time - 0.5 * dt
    fm = statistics.median(foam)
    result = {"cells": a.n ** 3, "ranks": a.ranks, "repeats": a.repeats,
              "openfoam_wall_s": fm, "openfoam_wall_s_min": min(foam), "openfoam_wall_s_max": max(foam),
              "openfoam_steady": steady, "openfoam_t_steady": foam_t, "openfoam_steps": foam_steps, "openfoam_dt": dt,
              "openfoam_ns_per_cell_step": 1e9 * fm / (foam_steps * a.n ** 3), "openfoam_max_err": foam_err[0],
              "openfoam_max_err_u_vertical": foam_err[1], "openfoam_max_err_v_horizontal": foam_err[2]}
    if hib:
        hm = statistics.median(hib)
        result.update({"hibmpm_wall_s": hm, "hibmpm_wall_s_min": min(hib), "hibmpm_wall_s_max": max(hib),
                       "hibmpm_max_err": hib_err, "cavity_time_to_solution_ratio": hm / fm})
    print("| code | grid | wall (s), median [min–max] | max_err vs A&K |")
    print("|---|---|---|---|")
    if hib:
        print(f"| hibmpm | 65^3 nodes, tanh 1.5 | {hm:.1f} [{min(hib):.1f}–{max(hib):.1f}] | {hib_err:.4f} |")
    print(f"| icoFoam | {a.n}^3 cells, uniform | {fm:.1f} [{min(foam):.1f}–{max(foam):.1f}] "
          f"| {foam_err[0]:.4f} |")
    if not steady:
        print(f"warning: icoFoam did not reach max|dU/dt| < 1e-4 by t = {a.end_time}", file=sys.stderr)
    with open(os.path.join(a.out, "result.json"), "w") as f:
        json.dump(result, f, indent=1)
    print(json.dumps(result))
    if hib:
        print(f"ratio={result['cavity_time_to_solution_ratio']:.4g}")


if __name__ == "__main__":
    sys.exit(main())
