#!/usr/bin/python3
"""`recoil mesh --vtu` output, read back with VTK (Debian's python3-vtk9).

Checks, independently of recoil's own numbers: the cell count equals the
facet count of --json; every cell is a triangle; the area recomputed here
from the points equals each part's area_m2 and the `area` cell data; the
`normal` cell data is the normalised cross product of the points; part_id
counts equal the per-part facet counts.

usage: mesh_vtu.py RECOIL SCENE
"""
import json
import math
import os
import subprocess
import sys
import tempfile

import vtk  # python3-vtk9
from vtk.util.numpy_support import vtk_to_numpy


def main():
    recoil, scene = sys.argv[1], sys.argv[2]
    failed = passed = 0

    def check(cond, what):
        nonlocal failed, passed
        if cond:
            passed += 1
        else:
            failed += 1
            print("FAIL: " + what)

    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "mesh.vtu")
        proc = subprocess.run([recoil, "mesh", scene, "--vtu", out, "--json"],
                              capture_output=True, text=True, timeout=300)
        check(proc.returncode == 0, "recoil mesh exit %d: %s" % (proc.returncode, proc.stderr))
        if proc.returncode != 0:
            print("%d passed, %d failed" % (passed, failed))
            return 1
        summary = json.loads(proc.stdout)
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(out)
        reader.Update()
        grid = reader.GetOutput()
        n = grid.GetNumberOfCells()
        check(n == summary["facets"], "cells %d vs facets %d" % (n, summary["facets"]))
        pts = vtk_to_numpy(grid.GetPoints().GetData())
        cd = grid.GetCellData()
        names = [cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays())]
        for want in ("part_id", "area", "normal", "active_sides", "front_material", "back_material"):
            check(want in names, "cell array %s present (have %s)" % (want, names))
        part = vtk_to_numpy(cd.GetArray("part_id"))
        area_cd = vtk_to_numpy(cd.GetArray("area"))
        normal_cd = vtk_to_numpy(cd.GetArray("normal"))
        nparts = len(summary["parts"])
        part_area = [0.0] * nparts
        part_count = [0] * nparts
        worst_area = worst_normal = 0.0
        ntri = 0
        for c in range(n):
            cell = grid.GetCell(c)
            ntri += cell.GetCellType() == vtk.VTK_TRIANGLE
            ids = [cell.GetPointId(k) for k in range(3)]
            p0, p1, p2 = (pts[i] for i in ids)
            u = [p1[k] - p0[k] for k in range(3)]
            v = [p2[k] - p0[k] for k in range(3)]
            cr = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
            norm = math.sqrt(sum(x * x for x in cr))
            a = 0.5 * norm
            p = int(part[c])
            part_area[p] += a
            part_count[p] += 1
            worst_area = max(worst_area, abs(a - area_cd[c]) / max(a, 1e-300))
            if norm > 0:
                worst_normal = max(worst_normal, max(abs(cr[k] / norm - normal_cd[c][k]) for k in range(3)))
        check(ntri == n, "%d of %d cells are triangles" % (ntri, n))
        check(worst_area < 1e-12, "cell area vs points: worst relative error %g" % worst_area)
        check(worst_normal < 1e-12, "cell normal vs points: worst error %g" % worst_normal)
        for p, info in enumerate(summary["parts"]):
            check(part_count[p] == info["facets"],
                  "part %s: %d cells vs %d facets" % (info["name"], part_count[p], info["facets"]))
            check(abs(part_area[p] - info["area_m2"]) <= 1e-10 * max(info["area_m2"], 1e-300),
                  "part %s: area from points %.15g vs %.15g" % (info["name"], part_area[p], info["area_m2"]))
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
