#!/usr/bin/python3
"""scripts/check-fences refuses each kind of fence violation.

usage: fences_refuse.py CHECK_FENCES SOURCE_ROOT

Copies SOURCE_ROOT/src to a temporary folder, checks that the copy passes,
then plants one violation at a time (each in a fresh copy of the file it
edits) and checks that check-fences exits 1 with a message naming the file
and the planted line and saying what is wrong; and that the violations
hidden in comments and strings are not refused.
"""
import os
import shutil
import subprocess
import sys
import tempfile

CHECK, ROOT = sys.argv[1], sys.argv[2]

# (file, text appended at its end, words the message must hold, or None
# when the text must pass)
CASES = [
    ("src/force/rc_force.c", "#include <cholmod.h>\n",
     ["#include <cholmod.h>", "CHOLMOD", "src/spd"]),
    ("src/scene/rc_scene.c", "#include <libxml/tree.h>\n",
     ["libxml/tree.h", "libxml2", "src/xml"]),
    ("src/trace/rc_trace.c", "#include <embree3/rtcore.h>\n",
     ["embree3/rtcore.h", "src/trace/rc_embree.c"]),
    ("src/thermal/rc_thermal.c", "#include <kinsol/kinsol.h>\n",
     ["kinsol/kinsol.h", "src/sundials"]),
    ("src/radiosity/rc_radiosity.c", "#include <klu.h>\n", ["klu.h", "src/sundials"]),
    ("src/study/rc_study.c", "#include <mpi.h>\n", ["mpi.h", "src/study/rc_mpi.c"]),
    ("src/study/rc_study_file.c", "#  include <libxml/parser.h>\n", ["libxml/parser.h"]),
    ("src/mesh/rc_mesh.c", "#include <gsl/gsl_math.h>\n",
     ["gsl/gsl_math.h", "not a C or POSIX header"]),
    ("src/mesh/rc_mesh.c", "static void *leak(void) { return malloc(8); }\n",
     ["raw malloc()", "rc_malloc"]),
    ("src/core/rc_num.c", "static void drop(void *p) { free (p); }\n", ["raw free()", "rc_free"]),
    ("src/spd/rc_spd.c", "static void *grow(void *p) { return realloc(p, 16); }\n",
     ["raw realloc()", "rc_realloc"]),
    ("src/mesh/rc_mesh.c", '#include "../force/rc_force.h"\n',
     ["../force/rc_force.h", "stage mesh may not include force"]),
    ("src/core/rc_num.c", '#include "../scene/rc_scene.h"\n',
     ["stage core may not include scene"]),
    ("src/xml/rc_xml.c", '#include "../study/rc_study_file.h"\n',
     ["stage xml may not include study"]),
    ("src/mesh/rc_mesh.c", '#include "rc_nowhere.h"\n', ["rc_nowhere.h", "no such file"]),
    # not violations: comments, strings, names that merely contain the words
    ("src/mesh/rc_mesh.c", "/* malloc(8); #include <cholmod.h> */\n", None),
    ("src/mesh/rc_mesh.c", "// free(p); realloc(p, 2)\n", None),
    ("src/mesh/rc_mesh.c", 'static const char *m_ = "malloc(3) and free()";\n', None),
    ("src/mesh/rc_mesh.c", "static void x_free(void *p) { rc_free(p); }\n", None),
    ("src/force/rc_force.c", '#include "../mesh/rc_mesh.h"\n', None),
]


def run(root):
    r = subprocess.run([sys.executable, CHECK, root], capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


def main():
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        shutil.copytree(os.path.join(ROOT, "src"), os.path.join(tmp, "src"))
        rc, out = run(tmp)
        if rc != 0:
            print("FAIL: the untouched copy of src/ is refused:\n" + out)
            return 1
        for rel, text, words in CASES:
            path = os.path.join(tmp, rel)
            with open(path, encoding="utf-8") as f:
                orig = f.read()
            line = orig.count("\n") + 1
            with open(path, "w", encoding="utf-8") as f:
                f.write(orig + text)
            rc, out = run(tmp)
            with open(path, "w", encoding="utf-8") as f:
                f.write(orig)
            what = "%s + %r" % (rel, text.strip())
            if words is None:
                ok = rc == 0
                why = "refused a non-violation" if not ok else ""
            else:
                first = out.splitlines()[0] if out else ""
                want = "%s:%d: " % (rel, line)
                ok = rc == 1 and first.startswith(want) and all(w in first for w in words)
                why = "" if ok else "expected exit 1 and %r with %s" % (want, words)
            print("%s %s%s" % ("ok  " if ok else "FAIL", what, "" if ok else ": " + why))
            if not ok:
                print("     got exit %d:\n%s" % (rc, out))
                failures += 1
    print("%d of %d cases failed" % (failures, len(CASES)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
