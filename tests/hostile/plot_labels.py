#!/usr/bin/python3
"""Finding 1 of issue 14: no user string reaches gnuplot unescaped.

A part whose name holds every special character of gnuplot and of the
shell (` $ " ' \\ ; newline @ { } % and a backquoted `touch` command) is
plotted by `recoil study --histogram --convergence --tornado` through its
temperature_K:PART output, and a parameter of the same name is on the
tornado's axis.  The test checks that the command did not run (its file
must not appear), that the three plots are made (PNG files), and that no
temporary is left.

usage: plot_labels.py RECOIL
"""
import os
import subprocess
import sys
import tempfile

# every special character; &#10; is a newline (a character reference, not an entity)
NAME = "rad`touch PWNED`$(touch PWNED2)$HOME&quot;'\\;&#10;@{x}%s%%_^&amp;~"

SCENE = """<scene>
  <material name="grey" diffuse="0.2" specular="0"/>
  <spacecraft mass="1"/>
  <part name="%s" material="grey" power="100">
    <sphere radius="0.5" segments="8" divisions="4"/>
  </part>
</scene>
""" % NAME

STUDY = """<study scene="scene.xml" mode="thermal" samples="40" seed="3" invalid="reject">
  <parameter name="%s" target="part:%s/power" distribution="uniform" min="50" max="150"/>
  <parameter name="k" target="material:grey/diffuse" distribution="uniform" min="0.1" max="0.3"/>
  <output name="temperature_K:%s"/>
</study>
""" % (NAME, NAME, NAME)


def main():
    recoil = os.path.abspath(sys.argv[1])
    failures = []
    with tempfile.TemporaryDirectory() as d:
        with open(os.path.join(d, "scene.xml"), "w") as f:
            f.write(SCENE)
        with open(os.path.join(d, "study.xml"), "w") as f:
            f.write(STUDY)
        pngs = ["h.png", "c.png", "t.png"]
        plain = NAME.replace("&#10;", "\n").replace("&amp;", "&").replace("&quot;", '"')
        out = "temperature_K:" + plain
        p = subprocess.run([recoil, "study", "study.xml", "--rays", "16", "--plot-output", out,
                            "--histogram", pngs[0], "--convergence", pngs[1],
                            "--tornado", pngs[2]],
                           cwd=d, capture_output=True, text=True, timeout=300)
        if p.returncode != 0:
            failures.append("exit %d: %s" % (p.returncode, p.stderr.strip()))
        for f in ("PWNED", "PWNED2"):
            if os.path.exists(os.path.join(d, f)):
                failures.append("the backquoted command ran (%s exists)" % f)
        for f in pngs:
            path = os.path.join(d, f)
            if not (os.path.exists(path) and open(path, "rb").read(8) == b"\x89PNG\r\n\x1a\n"):
                failures.append("%s is not a PNG" % f)
        left = sorted(set(os.listdir(d)) - {"scene.xml", "study.xml"} - set(pngs))
        if left:
            failures.append("files left: %s" % left)
        if "Sanitizer" in p.stderr or "runtime error" in p.stderr:
            failures.append("sanitizer report")
    for f in failures:
        print("FAIL: " + f)
    print("plot labels: %d failures" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
