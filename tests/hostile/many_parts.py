#!/usr/bin/python3
"""Finding 8 of issue 14 (scale): 40 000 parts are read in seconds, not
minutes (the duplicate-name check was quadratic: now a hash table), and
line numbers past 65 535 are right (libxml2 keeps 16 bits; the reader
records each element's line itself).

  - a scene of 40 000 parts (two lines each, so the last ones sit past line
    65 535): `recoil mesh` exits 0 within LIMIT_S CPU seconds and counts
    40 000 parts;
  - the same with a duplicate of the first part's name at the end: exit 2,
    one line `FILE:LINE: duplicate part name 'p0' (first at line 3)` with
    the duplicate's true line.
usage: many_parts.py RECOIL
"""
import json
import os
import resource
import subprocess
import sys
import tempfile

N = 40000
# CPU seconds (the machine may be shared: wall time says little).  Measured
# on 2 shared cores: 1 s release (before the fixes: 10 s
# release, over 600 s under ASan (realloc by one part), 90 s in the report).
LIMIT_S = 10.0


def scene(dup):
    lines = ['<scene>', ' <material name="b" emissivity="1"/>']
    for i in range(N):
        lines.append(' <part name="p%d" material="b" translate="%d 0 0">' % (i, 2 * i))
        lines.append('  <rectangle size="0.5 0.5"/></part>')
    if dup:
        lines.append(' <part name="p0" material="b"><rectangle size="1 1"/></part>')
    lines.append('</scene>')
    return "\n".join(lines) + "\n", len(lines) - 1


def main():
    recoil = sys.argv[1]
    failures = []
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "many.xml")
        text, _ = scene(False)
        open(path, "w").write(text)
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        p = subprocess.run([recoil, "mesh", path, "--json"], capture_output=True, text=True,
                           timeout=600)
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        dt = (r1.ru_utime + r1.ru_stime) - (r0.ru_utime + r0.ru_stime)
        if p.returncode != 0:
            failures.append("mesh: exit %d: %s" % (p.returncode, p.stderr[:300]))
        else:
            js = json.loads(p.stdout)
            if len(js["parts"]) != N:
                failures.append("%d parts reported, want %d" % (len(js["parts"]), N))
        if dt > LIMIT_S:
            failures.append("mesh of %d parts took %.1f s (limit %.0f s)" % (N, dt, LIMIT_S))
        print("%d parts: %.2f CPU s" % (N, dt))
        text, dup_line = scene(True)
        open(path, "w").write(text)
        p = subprocess.run([recoil, "mesh", path], capture_output=True, text=True, timeout=600)
        want = "%s:%d: duplicate part name 'p0' (first at line 3)" % (path, dup_line)
        if p.returncode != 2 or p.stderr.strip() != want or p.stdout:
            failures.append("duplicate: exit %d, %r, want %r" % (p.returncode, p.stderr, want))
        print(p.stderr.strip())
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
