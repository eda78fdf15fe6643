#!/usr/bin/python3
"""Finding 7 of issue 14: a failed write to standard output is an error.

Each command run with standard output on /dev/full (every write fails with
ENOSPC) must exit with status 1 and say so on standard error
(`recoil: writing standard output: ...`); the same commands on a pipe exit
0, so the failure is the device's.
usage: stdout_full.py RECOIL MESH_SCENE PLATE_SCENE CUBE_SCENE
"""
import os
import subprocess
import sys


def main():
    recoil, mesh_scene, plate, cube = sys.argv[1:5]
    cmds = [
        ["mesh", mesh_scene, "--json"],
        ["mesh", mesh_scene],
        ["solve", plate, "--mode", "emission", "--rays", "64"],
        ["solve", plate, "--mode", "emission", "--rays", "64", "--json"],
        ["transient", cube, "--duration", "60", "--output-interval", "30", "--rays", "64",
         "--initial", "300"],
        ["--version"],
    ]
    failures = []
    if not os.path.exists("/dev/full"):
        print("no /dev/full")
        return 77
    for c in cmds:
        ok = subprocess.run([recoil] + c, capture_output=True, text=True, timeout=300)
        if ok.returncode != 0 or not ok.stdout:
            failures.append("%s on a pipe: exit %d, %r" % (c, ok.returncode, ok.stderr))
        with open("/dev/full", "w") as full:
            p = subprocess.run([recoil] + c, stdout=full, stderr=subprocess.PIPE, text=True,
                               timeout=300)
        lines = p.stderr.splitlines()
        if not (p.returncode == 1 and lines and
                lines[-1].startswith("recoil: writing standard output: ")):
            failures.append("%s > /dev/full: exit %d, %r" % (c, p.returncode, p.stderr))
        print("%s: %s" % (" ".join(c[:1]), lines[-1] if lines else ""))
    for f in failures:
        print("FAIL: " + f)
    print("stdout full: %d commands, %d failures" % (len(cmds), len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
