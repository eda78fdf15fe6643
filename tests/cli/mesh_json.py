#!/usr/bin/env python3
"""`recoil mesh --json` on tests/scenes/analytic-areas.xml against areas
computed here from their formulas (flat faces: exact at any resolution),
and the facet counts implied by the explicit divisions.

usage: mesh_json.py RECOIL SCENE
"""
import json
import math
import subprocess
import sys


def main():
    recoil, scene = sys.argv[1], sys.argv[2]
    proc = subprocess.run([recoil, "mesh", scene, "--json"], capture_output=True, text=True,
                          timeout=120)
    passed = failed = 0

    def check(cond, what):
        nonlocal passed, failed
        passed += bool(cond)
        failed += not cond
        if not cond:
            print("FAIL: " + what)

    check(proc.returncode == 0, "exit %d: %s" % (proc.returncode, proc.stderr))
    if proc.returncode == 0:
        s = json.loads(proc.stdout)
        parts = {p["name"]: p for p in s["parts"]}
        a, b, c = 0.5, 0.7, 1.1
        n, R, L = 12, 1.0, 1.5
        want = {
            "plate": 1.0 * 0.6,
            "box": 2 * (a * b + b * c + c * a),
            "prism": n * 2 * R * math.sin(math.pi / n) * L + 2 * (n / 2) * R * R * math.sin(2 * math.pi / n),
            "triangle": 0.5 * 2 * 1,
            "lshape": 3.0,
        }
        for name, area in want.items():
            got = parts[name]["area_m2"]
            check(abs(got - area) <= 1e-12 * area, "%s area %.15g, want %.15g" % (name, got, area))
        check(parts["plate"]["facets"] == 2 * 10 * 6, "plate facets %d, want 120" % parts["plate"]["facets"])
        check(parts["triangle"]["facets"] == 1, "triangle facets")
        check(parts["lshape"]["facets"] == 4, "L-shape (6 vertices) facets %d, want 4" % parts["lshape"]["facets"])
        check(s["facets"] == sum(p["facets"] for p in s["parts"]), "total facets")
        check(abs(s["area_m2"] - sum(want.values())) <= 1e-12 * sum(want.values()), "total area")
        # plate rotated 90 deg about x then lifted by 1: spans y in [-0.3, 0.3] -> z in [0.7, 1.3]
        lo, hi = parts["plate"]["bbox_min_m"], parts["plate"]["bbox_max_m"]
        check(abs(lo[2] - 0.7) < 1e-12 and abs(hi[2] - 1.3) < 1e-12, "plate z range %s %s" % (lo, hi))
        check(abs(lo[1]) < 1e-12 and abs(hi[1]) < 1e-12, "plate lies in y = 0")
        for name in ("box", "prism"):
            q = parts[name]["quality"]
            check(q["boundary_edges"] == 0 and q["inconsistent_edges"] == 0,
                  "%s closed and consistently wound: %s" % (name, q))
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
