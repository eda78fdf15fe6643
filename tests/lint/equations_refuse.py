#!/usr/bin/python3
"""tests/lint/equations.py refuses each kind of mismatch, on a small tree.

usage: equations_refuse.py EQUATIONS_PY

A temporary tree holds a docs/theory.md of four labelled equations (one
reference only) and a src/a.c citing the others; each case edits one of the
two and checks the exit status and the FILE:LINE message.
"""
import os
import subprocess
import sys
import tempfile

CHECK = sys.argv[1]
THEORY = """# theory

    x = 1                                  (1)
    y = 2,   z = 3                         (2a)
    w = 4                                  (2b)
    v = 5                                  (H1)

Reference only: Eq. 1 (stated for the reader).
"""
SOURCE = "/* docs/theory.md, Eqs. 2a-2b and Eq. H1 */\n"

# (theory.md, src/a.c, extra args, expected exit, text the output must hold)
CASES = [
    (THEORY, SOURCE, [], 0, "0 problems"),
    (THEORY, SOURCE + "/* Eq. 7 */\n", [], 1, "src/a.c:2: Eq. 7 is not defined"),
    (THEORY, SOURCE + "/* Eqs. 2b-2a */\n", [], 1, "src/a.c:2: Eqs. 2b–2a: the range runs backwards"),
    (THEORY, "/* Eq. 2a and Eq. H1 */\n", [], 1, "docs/theory.md:5: (2b) is cited nowhere"),
    (THEORY + "    u = 6                                  (2a)\n", SOURCE, [], 1,
     "docs/theory.md:9: (2a) defined twice (first at line 4)"),
    (THEORY, SOURCE + "/* Eq. 1 */\n", [], 1, "docs/theory.md:3: (1) is listed as reference only but cited"),
    (THEORY, "/* Eqs. 2a-2b and (H1) */\n", [], 1, 'src/a.c:1: (H1): cite as "(Eq. H1)"'),
    (THEORY, "/* Eqs. 2a-2b and (H1) */\n", ["--style-warn"], 0, "warning: src/a.c:1: (H1)"),
    (THEORY, "/* Eq. 2 */\n/* Eq. H1 */\n", [], 0, "0 problems"),  # Eq. 2: all of 2a, 2b
    (THEORY, SOURCE + "/* paper Eq. 9 */ free(J2);\n", [], 0, "0 problems"),
]


def main():
    failures = 0
    for k, (theory, source, extra, want_rc, want_text) in enumerate(CASES):
        with tempfile.TemporaryDirectory() as tmp:
            os.makedirs(os.path.join(tmp, "docs"))
            os.makedirs(os.path.join(tmp, "src"))
            with open(os.path.join(tmp, "docs", "theory.md"), "w", encoding="utf-8") as f:
                f.write(theory)
            with open(os.path.join(tmp, "src", "a.c"), "w", encoding="utf-8") as f:
                f.write(source)
            r = subprocess.run([sys.executable, CHECK, tmp] + extra, capture_output=True, text=True)
            ok = r.returncode == want_rc and want_text in r.stdout
            print("%s case %d: exit %d, %r" % ("ok  " if ok else "FAIL", k, want_rc, want_text))
            if not ok:
                print("     got exit %d:\n%s" % (r.returncode, r.stdout + r.stderr))
                failures += 1
    print("%d of %d cases failed" % (failures, len(CASES)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
