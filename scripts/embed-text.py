#!/usr/bin/env python3
"""Embed a text file in C as `const char NAME[]` (used for the RELAX NG schemas)."""
import sys

name, src, dst = sys.argv[1], sys.argv[2], sys.argv[3]
data = open(src, "rb").read()
with open(dst, "w") as out:
    out.write("/* Generated from %s by scripts/embed-text.py; do not edit. */\n" % src.split("/")[-1])
    out.write("extern const char %s[];\n" % name)
    out.write("const char %s[] = {\n" % name)
    for i in range(0, len(data), 16):
        # bytes above 127 (UTF-8 text) through an explicit cast: char may be signed
        out.write("  " + ", ".join("%d" % b if b < 128 else "(char)0x%02X" % b
                                   for b in data[i:i + 16]) + ",\n")
    out.write("  0};\n")
