#!/usr/bin/python3
"""Findings 2 and 5 of issue 14: a --load file is checked field by field
against the scene before use (rc_trace_check).

A valid file is written with `viewfactors --save` on a tiny two-part scene
(two channels: a specular material); each case patches one field (part
count, an index, an offset, a NaN, negative or out-of-range factor, escape,
variance, momentum, an active flag, a broken row closure), recomputes the
trailing checksum with the file's hash (written again here from
rc_trace_io.c: SplitMix64-chained 64-bit little-endian words) and runs
`solve --load` on it: each must end in exit 2 and one `FILE:0: ...` line
naming the problem, nothing on stdout, and no sanitizer report.  The
unpatched file loads (exit 0), so the patching itself is right.

usage: trace_file.py RECOIL
"""
import math
import os
import re
import struct
import subprocess
import sys
import tempfile

SCENE = """<scene>
  <material name="black" emissivity="1"/>
  <material name="shiny" diffuse="0.3" specular="0.5" phong="4"/>
  <spacecraft mass="1"/>
  <part name="a" material="black" power="10" sides="front">
    <rectangle size="1 1" divisions="1 1"/></part>
  <part name="b" material="shiny" rotate="1 0 0 180" translate="0 0 0.5" sides="front">
    <rectangle size="1 1" divisions="1 1"/></part>
</scene>
"""
M64 = (1 << 64) - 1


def mix64(z):
    z = (z + 0x9E3779B97F4A7C15) & M64
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M64
    return z ^ (z >> 31)


def checksum(data):
    """hasher_init(0), hasher_feed(data), hasher_final of rc_trace_io.c."""
    h = mix64(0)
    n8 = len(data) // 8 * 8
    for (w,) in struct.iter_unpack("<Q", data[:n8]):
        h = mix64(h ^ w)
    if len(data) > n8:
        h = mix64(h ^ int.from_bytes(data[n8:].ljust(8, b"\0"), "little"))
    return mix64(h ^ len(data))


def layout(data):
    """Offsets of the fields of a saved file (rc_trace_save)."""
    off = {}
    nfacet, npart = struct.unpack_from("<QQ", data, 16)
    nchannel = struct.unpack_from("<I", data, 52)[0]
    nnz = [struct.unpack_from("<Q", data, 56 + 16 * c)[0] for c in range(2)]
    pnnz = [struct.unpack_from("<Q", data, 64 + 16 * c)[0] for c in range(2)]
    groups = struct.unpack_from("<I", data, 124)[0]
    off["npart"] = 24
    off["groups"] = 124
    pos = 8 + 4 + 4 + 8 * 4 + 4 + 4 + 16 * 2 + 4 + 4 + 8 * 3 + 4 + 4 + 8 * 3
    nface = 2 * nfacet
    off["active"] = pos
    pos += nface
    for c in range(nchannel):
        for name, size in (("row", 8 * (nface + 1)), ("col", 4 * nnz[c]), ("val", 8 * nnz[c]),
                           ("escape", 8 * nface), ("escape_var", 8 * nface),
                           ("emom", 24 * nface), ("emom_var", 24 * nface),
                           ("etorque", 24 * nface), ("rmom", 24 * nface),
                           ("rtorque", 24 * nface), ("prow", 8 * (nface + 1)),
                           ("pcol", 4 * pnnz[c]), ("pval", 8 * pnnz[c]), ("pvar", 8 * pnnz[c]),
                           ("pmom", 24 * pnnz[c]), ("ptorque", 24 * pnnz[c]),
                           ("bval", 4 * groups * nnz[c]), ("besc", 8 * groups * nface),
                           ("bemom", 24 * groups * nface), ("betor", 24 * groups * nface)):
            off["%s%d" % (name, c)] = pos
            pos += size
    return off, nface, nnz, nchannel


def main():
    recoil = sys.argv[1]
    failures = []
    with tempfile.TemporaryDirectory() as d:
        scene = os.path.join(d, "scene.xml")
        with open(scene, "w") as f:
            f.write(SCENE)
        good = os.path.join(d, "good.rcf")
        args = ["--rays", "64"]
        p = subprocess.run([recoil, "viewfactors", scene, "--save", good] + args,
                           capture_output=True, text=True, timeout=120)
        if p.returncode != 0:
            print("FAIL: --save: %s" % p.stderr)
            return 1
        data = open(good, "rb").read()
        off, nface, nnz, nchannel = layout(data)
        if checksum(data[:-8]) != struct.unpack("<Q", data[-8:])[0]:
            print("FAIL: the checksum written here differs from the file's")
            return 1
        if nchannel != 2 or nnz[0] == 0:
            print("FAIL: want two channels with entries, got %d, %s" % (nchannel, nnz))
            return 1
        # the first active face (the front of facet 0 of part a)
        act = [i for i in range(nface) if data[off["active"] + i]]
        i0 = act[0]
        inactive = [i for i in range(nface) if not data[off["active"] + i]][0]
        u64, f64 = "<Q", "<d"
        cases = [
            # name, [(field, index, format, value)], message
            ("unpatched", [], None),
            ("more parts", [("npart", 0, u64, 3)], "3 parts, the scene has 2"),
            ("fewer parts", [("npart", 0, u64, 1)], "corrupt saved factors"),
            ("column out of range", [("col0", 0, "<I", nface + 7)], "corrupt saved factors"),
            ("offset beyond nnz", [("row0", nface, u64, nnz[0] + 1)], "corrupt saved factors"),
            ("offsets decrease", [("row0", i0 + 1, u64, 0)], "corrupt saved factors"),
            ("part column", [("pcol0", 0, "<I", 1 << 30)], "corrupt saved factors"),
            ("NaN factor", [("val0", 0, f64, math.nan)], "factor[0] = nan"),
            ("negative factor", [("val0", 0, f64, -44.0)], "factor[0] = -44"),
            ("factor above 1", [("val1", 0, f64, 1.5)], "specular channel"),
            ("closure broken", [("val0", 0, f64, 0.999)], "closure"),
            ("escape above 1", [("escape0", i0, f64, 2.0)], "escape[%d] = 2" % i0),
            ("negative variance", [("escape_var0", i0, f64, -1e-3)], "escape variance"),
            ("infinite variance", [("pvar0", 0, f64, math.inf)], "part factor variance"),
            ("NaN escape momentum", [("emom0", 3 * i0, f64, math.nan)], "escape momentum"),
            ("recoil too long", [("rmom0", 3 * i0 + 2, f64, 1.5)], "recoil"),
            ("infinite moment", [("rtorque0", 0, f64, math.inf)], "recoil moment"),
            ("part momentum", [("pmom0", 0, f64, 1e6)], "part momentum"),
            ("NaN part factor", [("pval0", 0, f64, math.nan)], "part factor"),
            ("active flag", [("active", inactive, "<B", 1)], "face %d is active there" % inactive),
            ("group count", [("groups", 0, "<I", 3)], "corrupt saved factors"),
            ("group factor", [("bval0", 0, "<f", 1.5)], "group factor[0] = 1.5"),
            ("NaN group escape", [("besc1", 0, f64, math.nan)], "group escape"),
            ("group momentum", [("bemom0", 0, f64, 7.0)], "group escape momentum"),
        ]
        for name, patches, want in cases:
            b = bytearray(data)
            for field, index, fmt, value in patches:
                struct.pack_into(fmt, b, off[field] + index * struct.calcsize(fmt), value)
            struct.pack_into("<Q", b, len(b) - 8, checksum(bytes(b[:-8])))
            path = os.path.join(d, "case.rcf")
            open(path, "wb").write(b)
            p = subprocess.run([recoil, "solve", scene, "--mode", "emission", "--load", path] +
                               args, capture_output=True, text=True, timeout=120)
            lines = p.stderr.splitlines()
            if want is None:
                if p.returncode != 0:
                    failures.append("%s: exit %d: %s" % (name, p.returncode, p.stderr))
                continue
            ok = (p.returncode == 2 and len(lines) == 1 and p.stdout == "" and
                  re.match(r"^%s:0: " % re.escape(path), lines[0]) and want in lines[0])
            if not ok:
                failures.append("%s: exit %d, stdout %d bytes, stderr %r (want %r)" %
                                (name, p.returncode, len(p.stdout), p.stderr, want))
            else:
                print("%s: %s" % (name, lines[0]))
        left = sorted(set(os.listdir(d)) - {"scene.xml", "good.rcf", "case.rcf"})
        if left:
            failures.append("files left: %s" % left)
    for f in failures:
        print("FAIL: " + f)
    print("trace file: %d cases, %d failures" % (len(cases), len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
