#!/usr/bin/python3
"""Findings 4 and 6 of issue 14: DTDs and entities are refused, fast.

Scene and study files need neither DTDs nor entities.  Each case is written
here and must end in exit status 2, one `FILE:LINE: ...` line naming the
DOCTYPE's line (or the entity's), nothing on stdout, no output file, within
TIME_LIMIT_S seconds (the expansion would take far longer and far more
memory):
  - billion laughs: ten levels of ten-fold nested internal entities;
  - one 100 kB internal entity used 2000 times in an attribute (200 MB);
  - a DOCTYPE with an external SYSTEM identifier (nothing is loaded);
  - a study file with an internal subset, `samples="2&z;"` (read as 20000
    by a reader of the first text node, run as 2);
  - an undefined entity in an attribute (no DTD).
usage: xml_entities.py RECOIL
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

TIME_LIMIT_S = 5.0


def laughs():
    t = '<!-- billion laughs -->\n<!DOCTYPE scene [\n <!ENTITY lol0 "lol">\n'
    for i in range(1, 10):
        t += ' <!ENTITY lol%d "%s">\n' % (i, ("&lol%d;" % (i - 1)) * 10)
    return t + ']>\n<scene>\n  <material name="&lol9;" emissivity="1"/>\n</scene>\n', 2


def attr_entity():
    return ('<!-- one 100 kB entity 2000 times -->\n<!DOCTYPE scene [<!ENTITY e "%s">]>\n'
            '<scene>\n  <material name="%s" emissivity="1"/>\n</scene>\n' %
            ("x" * 100000, "&e;" * 2000)), 2


def system_dtd():
    return '<?xml version="1.0"?>\n\n<!DOCTYPE scene SYSTEM "file:///etc/passwd">\n<scene/>\n', 3


def study_entity():
    return ('<!DOCTYPE study [<!ENTITY z "0000">]>\n'
            '<study mode="paper" samples="2&z;" seed="1">\n'
            '  <parameter name="k" target="paper:kd1" distribution="uniform" min="0.2" max="0.4"/>\n'
            '  <output name="acceleration_z_m_s2"/>\n</study>\n'), 1


def undefined_entity():
    return '<scene>\n  <material name="a&z;" emissivity="1"/>\n</scene>\n', 2


CASES = [("laughs.xml", "mesh", laughs, "DTDs and entities are not accepted"),
         ("attr-entity.xml", "mesh", attr_entity, "DTDs and entities are not accepted"),
         ("system-dtd.xml", "mesh", system_dtd, "DTDs and entities are not accepted"),
         ("study-entity.xml", "study", study_entity, "DTDs and entities are not accepted"),
         ("undefined-entity.xml", "mesh", undefined_entity, "Entity 'z' not defined")]


def main():
    recoil = sys.argv[1]
    failures = []
    with tempfile.TemporaryDirectory() as d:
        for name, cmd, make, want in CASES:
            text, line = make()
            path = os.path.join(d, name)
            open(path, "w").write(text)
            out = os.path.join(d, "out")
            os.mkdir(out)
            outopt = ["--csv", os.path.join(out, "s.csv")] if cmd == "study" else \
                ["--vtu", os.path.join(out, "m.vtu")]
            t0 = time.time()
            p = subprocess.run([recoil, cmd, path] + outopt, capture_output=True, text=True,
                               timeout=120)
            dt = time.time() - t0
            lines = p.stderr.splitlines()
            ok = (p.returncode == 2 and len(lines) == 1 and p.stdout == "" and
                  re.match(r"^%s:%d: " % (re.escape(path), line), lines[0]) and
                  want in lines[0])
            if not ok:
                failures.append("%s: exit %d, stdout %d bytes, stderr %r (want line %d: %s)" %
                                (name, p.returncode, len(p.stdout), p.stderr[:300], line, want))
            if dt > TIME_LIMIT_S:
                failures.append("%s: took %.1f s" % (name, dt))
            if os.listdir(out):
                failures.append("%s: files left %s" % (name, os.listdir(out)))
            shutil.rmtree(out)
            print("%s: %.3f s: %s" % (name, dt, lines[0] if lines else ""))
    for f in failures:
        print("FAIL: " + f)
    print("xml entities: %d cases, %d failures" % (len(CASES), len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
