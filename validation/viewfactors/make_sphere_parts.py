#!/usr/bin/env python3
"""Writes sphere-cap.obj and sphere-rest.obj: a UV sphere (r = 1 m, 96
segments, 48 bands pole to pole, vertices on the sphere) cut at the polar
angle 60 deg (band 16), both wound counter-clockwise seen from the centre
(front faces inward). Used by sphere-interior.xml."""
import math

R, SEG, BANDS, CUT = 1.0, 96, 48, 16


def point(b, s):
    th = math.pi * b / BANDS
    ph = 2 * math.pi * s / SEG
    return (R * math.sin(th) * math.cos(ph), R * math.sin(th) * math.sin(ph), R * math.cos(th))


def write(name, b0, b1):
    verts, index, faces = [], {}, []

    def vid(b, s):
        key = (b, 0) if b in (0, BANDS) else (b, s % SEG)
        if key not in index:
            index[key] = len(verts) + 1
            verts.append(point(*key))
        return index[key]

    for b in range(b0, b1):
        for s in range(SEG):
            a, c = vid(b, s), vid(b, s + 1)
            d, e = vid(b + 1, s), vid(b + 1, s + 1)
            # outward CCW would be (a, d, e) / (a, e, c); inward: reversed
            if b != 0:
                faces.append((a, c, e))
            if b + 1 != BANDS:
                faces.append((a, e, d))
            elif b != 0:
                pass
    with open(name, "w") as f:
        f.write("# %s: bands %d-%d of a UV sphere r=%g (make_sphere_parts.py), front inward\n" %
                (name, b0, b1, R))
        for v in verts:
            f.write("v %.17g %.17g %.17g\n" % v)
        for t in faces:
            f.write("f %d %d %d\n" % t)


write("sphere-cap.obj", 0, CUT)
write("sphere-rest.obj", CUT, BANDS)
