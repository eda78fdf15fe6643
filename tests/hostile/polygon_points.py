#!/usr/bin/python3
"""Finding 8 of issue 14 (polygons):
  - a convex regular 10 000-gon of circumradius 1 m (refused before: its
    consecutive-point triangles are far below the area tolerance) meshes
    into n - 2 = 9998 facets of total area (n/2) sin(2 pi/n) (the exact
    area of the inscribed n-gon, to 1e-12 relative);
  - a polygon of 20 001 points (over RC_TESS_POLYGON_MAX_POINTS) is refused:
    exit 2, one `FILE:LINE: polygon has 20001 points, more than the limit of
    20000 ...` line, no output file.
usage: polygon_points.py RECOIL
"""
import json
import math
import os
import subprocess
import sys
import tempfile


def ngon(n):
    pts = " ".join("%.17g %.17g 0" % (math.cos(2 * math.pi * i / n), math.sin(2 * math.pi * i / n))
                   for i in range(n))
    return ('<scene>\n <material name="b" emissivity="1"/>\n'
            ' <part name="p" material="b">\n  <polygon points="%s"/></part>\n</scene>\n' % pts)


def main():
    recoil = sys.argv[1]
    failures = []
    with tempfile.TemporaryDirectory() as d:
        n = 10000
        path = os.path.join(d, "ngon.xml")
        open(path, "w").write(ngon(n))
        p = subprocess.run([recoil, "mesh", path, "--json"], capture_output=True, text=True,
                           timeout=300)
        if p.returncode != 0:
            failures.append("%d-gon: exit %d: %s" % (n, p.returncode, p.stderr))
        else:
            part = json.loads(p.stdout)["parts"][0]
            want = n / 2 * math.sin(2 * math.pi / n)
            if part["facets"] != n - 2:
                failures.append("%d-gon: %d facets, want %d" % (n, part["facets"], n - 2))
            if abs(part["area_m2"] - want) > 1e-12 * want:
                failures.append("%d-gon: area %.17g, want %.17g" % (n, part["area_m2"], want))
            print("%d-gon: %d facets, area %.15g (exact %.15g)" % (n, part["facets"],
                                                                  part["area_m2"], want))
        path = os.path.join(d, "big.xml")
        open(path, "w").write(ngon(20001))
        vtu = os.path.join(d, "big.vtu")
        p = subprocess.run([recoil, "mesh", path, "--vtu", vtu], capture_output=True, text=True,
                           timeout=300)
        want = "%s:4: polygon has 20001 points, more than the limit of 20000" % path
        if p.returncode != 2 or not p.stderr.startswith(want) or len(p.stderr.splitlines()) != 1:
            failures.append("20001 points: exit %d, %r" % (p.returncode, p.stderr))
        if os.path.exists(vtu) or [f for f in os.listdir(d) if ".tmp." in f]:
            failures.append("files left: %s" % os.listdir(d))
        print(p.stderr.strip()[:120])
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
