#!/usr/bin/python3
"""Finding 8 of issue 14 (unbounded reads): inputs are bounded.

Each case must end in exit status 2, one `FILE:0: ...` line naming the
file and the problem, nothing on stdout, no output file, within
TIME_LIMIT_S (nothing is read without limit):
  - /dev/zero as the scene (a device: not a regular file);
  - a FIFO as the scene (refused without opening it: no hang);
  - a mesh file that is a link to /dev/zero;
  - a sparse scene of 64 MiB + 1 byte (over the 64 MiB limit of XML files);
  - a sparse STL of 1 GiB + 1 byte (over the 1 GiB limit of meshes);
  - a study file that is /dev/zero.
usage: input_limits.py RECOIL
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

TIME_LIMIT_S = 20.0


def main():
    recoil = sys.argv[1]
    failures = []
    with tempfile.TemporaryDirectory() as d:
        fifo = os.path.join(d, "fifo.xml")
        os.mkfifo(fifo)
        os.symlink("/dev/zero", os.path.join(d, "zero.stl"))
        mesh_scene = os.path.join(d, "mesh-zero.xml")
        open(mesh_scene, "w").write('<scene>\n <material name="b" emissivity="1"/>\n'
                                    ' <part name="p" material="b"><mesh file="zero.stl"/></part>\n'
                                    '</scene>\n')
        big_xml = os.path.join(d, "big.xml")
        with open(big_xml, "wb") as f:
            f.write(b"<scene>")
            f.truncate((64 << 20) + 1)
        big_stl = os.path.join(d, "big.stl")
        with open(big_stl, "wb") as f:
            f.truncate((1 << 30) + 1)
        big_scene = os.path.join(d, "mesh-big.xml")
        open(big_scene, "w").write('<scene>\n <material name="b" emissivity="1"/>\n'
                                   ' <part name="p" material="b"><mesh file="big.stl"/></part>\n'
                                   '</scene>\n')
        cases = [
            ("mesh", "/dev/zero", "/dev/zero", "is not a regular file (a device)"),
            ("mesh", fifo, fifo, "is not a regular file (a FIFO)"),
            ("mesh", mesh_scene, os.path.join(d, "zero.stl"), "is not a regular file (a device)"),
            ("mesh", big_xml, big_xml, "file too large: 67108865 bytes, the limit is 64 MiB"),
            ("mesh", big_scene, os.path.join(d, "big.stl"),
             "file too large: 1073741825 bytes, the limit is 1024 MiB"),
            ("study", "/dev/zero", "/dev/zero", "is not a regular file (a device)"),
        ]
        for cmd, path, file, want in cases:
            out = os.path.join(d, "out")
            os.mkdir(out)
            opt = ["--csv", os.path.join(out, "o.csv")] if cmd == "study" else \
                ["--vtu", os.path.join(out, "o.vtu")]
            t0 = time.time()
            p = subprocess.run([recoil, cmd, path] + opt, capture_output=True, text=True,
                               timeout=120)
            dt = time.time() - t0
            lines = p.stderr.splitlines()
            ok = (p.returncode == 2 and len(lines) == 1 and p.stdout == "" and
                  re.match(r"^(.*/)?%s:0: " % re.escape(os.path.basename(file)), lines[0]) and
                  want in lines[0])
            if not ok:
                failures.append("%s %s: exit %d, %r (want %s:0: %s)" %
                                (cmd, path, p.returncode, p.stderr[:300], file, want))
            if dt > TIME_LIMIT_S:
                failures.append("%s %s: took %.1f s" % (cmd, path, dt))
            if os.listdir(out):
                failures.append("%s %s: files left %s" % (cmd, path, os.listdir(out)))
            shutil.rmtree(out)
            print("%s %s: %s" % (cmd, os.path.basename(path), lines[0] if lines else ""))
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
