#!/usr/bin/env python3
"""Command-line contract of `recoil pointlike` and `recoil compare` for
errors that tests/cli/bad_input.py cannot express (usage errors carry no
FILE:LINE): exit status 2, exactly one line on stderr, nothing on stdout.

usage: usage.py RECOIL
"""
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def run(recoil, args, want_re):
    proc = subprocess.run([recoil] + args, capture_output=True, text=True, timeout=120)
    fails = []
    if proc.returncode != 2:
        fails.append("exit status %d, want 2" % proc.returncode)
    lines = proc.stderr.splitlines()
    if len(lines) != 1:
        fails.append("stderr has %d lines, want 1: %r" % (len(lines), proc.stderr[:300]))
    elif not re.search(want_re, lines[0]):
        fails.append("stderr %r lacks %r" % (lines[0], want_re))
    if proc.stdout:
        fails.append("stdout not empty: %r" % proc.stdout[:200])
    print("%s: %s" % (" ".join(args[:3]), lines[0] if lines else ""))
    for f in fails:
        print("  FAIL: " + f)
    return len(fails) == 0


def main():
    recoil = sys.argv[1]
    scene = os.path.join(HERE, "sources.xml")
    cases = [
        (["pointlike", scene, "--reflections", "-1"],
         r"^recoil: pointlike: --reflections must be >= 0, got -1$"),
        (["pointlike", scene, "--phong-normalisation", "blinn"],
         r"^recoil: pointlike: unknown --phong-normalisation 'blinn'"),
        (["pointlike", scene, "--tolerance", "0"], r"^recoil: pointlike: --tolerance must lie in"),
        (["compare", scene, "--reflections", "-2"],
         r"^recoil: compare: --reflections must be >= 0, got -2$"),
        # a <source> without part=: the finite-element run would not know its part
        (["compare", scene], r"sources\.xml:\d+: compare: source 'one' names no part"),
    ]
    ok = sum(run(recoil, a, w) for a, w in cases)
    print("%d passed, %d failed" % (ok, len(cases) - ok))
    return 0 if ok == len(cases) else 1


if __name__ == "__main__":
    sys.exit(main())
