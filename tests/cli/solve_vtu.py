#!/usr/bin/python3
"""`recoil solve --mode emission --vtu`: read the VTU back with VTK and check
that the force density, integrated over each part's facets (area from the
points, computed here), gives that part's force of --json, and that the
radiosity/irradiation/absorbed fields are present and finite.
usage: solve_vtu.py RECOIL SCENE
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import vtk  # python3-vtk9
from vtk.util.numpy_support import vtk_to_numpy


def main():
    recoil, scene = sys.argv[1], sys.argv[2]
    passed = failed = 0

    def check(cond, what):
        nonlocal passed, failed
        passed += bool(cond)
        failed += not cond
        if not cond:
            print("FAIL: " + what)

    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "f.vtu")
        p = subprocess.run([recoil, "solve", scene, "--mode", "emission", "--vtu", out, "--json"],
                           capture_output=True, text=True, timeout=300)
        check(p.returncode == 0, "solve: %s" % p.stderr)
        if p.returncode == 0:
            res = json.loads(p.stdout)
            r = vtk.vtkXMLUnstructuredGridReader()
            r.SetFileName(out)
            r.Update()
            g = r.GetOutput()
            cd = g.GetCellData()
            pts = vtk_to_numpy(g.GetPoints().GetData())
            conn = np.array([[g.GetCell(c).GetPointId(k) for k in range(3)]
                             for c in range(g.GetNumberOfCells())])
            tri = pts[conn]
            area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
            fd = vtk_to_numpy(cd.GetArray("force_density_N_m2"))
            part = vtk_to_numpy(cd.GetArray("part_id"))
            scale = res["energy"]["emitted_W"] / 299792458.0
            for q, info in enumerate(res["parts"]):
                f = (fd[part == q] * area[part == q, None]).sum(axis=0)
                err = np.abs(f - np.array(info["force_N"])).max()
                check(err <= 1e-9 * scale, "part %s: integrated %s vs %s" % (info["name"], f, info["force_N"]))
            for name in ("radiosity_front_W_m2", "irradiation_front_W_m2", "absorbed_front_W_m2"):
                arr = cd.GetArray(name)
                check(arr is not None and np.isfinite(vtk_to_numpy(arr)).all(), name)
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
