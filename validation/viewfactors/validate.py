#!/usr/bin/python3
"""Validation of the ray-traced exchange factors (recoil viewfactors).

Each case: its scene in this folder, the reference formula (catalogue case
of Howell's "A Catalog of Radiation Heat Transfer Configuration Factors",
or a quadrature written here), a tolerance, and the value recoil reports
at the default 1000 rays per face. Curved surfaces are tessellated finely
(256 segments on disks) so that the polygon error is below 0.05 %.

usage: validate.py RECOIL [--write]   (--write regenerates RESULTS.md)
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from vlib import Report, gauss, recoil  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def c11(a, b, c):
    """Howell C-11: directly opposed parallel rectangles a x b at distance c."""
    X, Y = a / c, b / c
    t = math.log(math.sqrt((1 + X * X) * (1 + Y * Y) / (1 + X * X + Y * Y)))
    t += X * math.sqrt(1 + Y * Y) * math.atan(X / math.sqrt(1 + Y * Y))
    t += Y * math.sqrt(1 + X * X) * math.atan(Y / math.sqrt(1 + X * X))
    t -= X * math.atan(X) + Y * math.atan(Y)
    return 2.0 / (math.pi * X * Y) * t


def c14(l, w, h):
    """Howell C-14: from rectangle 1 (width w) to rectangle 2 (height h), both
    of length l along their common edge, at 90 degrees."""
    W, H = w / l, h / l
    A = (1 + W * W) * (1 + H * H) / (1 + W * W + H * H)
    B = (W * W * (1 + W * W + H * H) / ((1 + W * W) * (W * W + H * H))) ** (W * W)
    C = (H * H * (1 + H * H + W * W) / ((1 + H * H) * (H * H + W * W))) ** (H * H)
    s = math.sqrt(H * H + W * W)
    return (W * math.atan(1 / W) + H * math.atan(1 / H) - s * math.atan(1 / s)
            + 0.25 * math.log(A * B * C)) / (math.pi * W)


def c41(r1, r2, h):
    """Howell C-41: coaxial parallel disks, from r1 to r2 at distance h."""
    R1, R2 = r1 / h, r2 / h
    S = 1 + (1 + R2 * R2) / (R1 * R1)
    return 0.5 * (S - math.sqrt(S * S - 4 * (r2 / r1) ** 2))


def element_to_disk(r, h, a):
    """Differential element parallel to a disk of radius r at distance h,
    offset a from its axis (Howell B-13): with H = h/a, R = r/a,
    Z = 1 + H^2 + R^2, F = (1/2)(1 - (Z - 2 R^2)/sqrt(Z^2 - 4 R^2));
    on the axis r^2/(r^2 + h^2)."""
    if a == 0:
        return r * r / (r * r + h * h)
    H, R = h / a, r / a
    Z = 1 + H * H + R * R
    return 0.5 * (1 - (Z - 2 * R * R) / math.sqrt(Z * Z - 4 * R * R))


def element_to_disk_quadrature(r, h, a, n=400):
    """The same by polar Gauss-Legendre quadrature over the disk:
    F = int cos th1 cos th2 / (pi s^2) dA = int h^2 / (pi s^4) dA."""
    rho, wr = gauss(n, 0.0, r)
    ph, wp = gauss(n, 0.0, 2 * math.pi)
    RR, PP = np.meshgrid(rho, ph, indexing="ij")
    s2 = (RR * np.cos(PP) - a) ** 2 + (RR * np.sin(PP)) ** 2 + h * h
    return float(np.sum(np.outer(wr, wp) * RR * h * h / (math.pi * s2 * s2)))


def crossed_cylinders(r, D):
    """Two infinitely long parallel cylinders of radius r, centres D apart
    (crossed-strings method): F = (1/pi)(sqrt(X^2 - 1) + asin(1/X) - X),
    X = D/(2r)."""
    X = D / (2 * r)
    return (math.sqrt(X * X - 1) + math.asin(1 / X) - X) / math.pi


def blocked_squares(h=1.0, hb=0.5, b=0.4, n=48):
    """Unit squares at z = 0 and z = h with a centred b x b blocker halfway.
    A ray from x1 to x2 crosses z = hb = h/2 at the midpoint, so it is
    blocked iff |x1 + x2| < b and |y1 + y2| < b (coordinates in [-1/2, 1/2]).
    With u = x1 - x2, s = x1 + x2 (Jacobian 1/2) the x-integral of the
    visibility has total length L(u) = 2(1 - |u|) in s and blocked length
    B(u) = min(2b, L(u)), so
      F = (1/pi) int int du dv (1/4) k(u, v) [L(u) L(v) - B(u) B(v)],
      k = h^2 / (u^2 + v^2 + h^2)^2,
    by composite Gauss-Legendre with breaks at the kinks u = 0, 1 - b."""
    assert abs(hb - h / 2) < 1e-15
    edges = [-1.0, -(1 - b), 0.0, 1 - b, 1.0]
    us, ws = [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        x, w = gauss(n, lo, hi)
        us.append(x)
        ws.append(w)
    u, w = np.concatenate(us), np.concatenate(ws)
    U, V = np.meshgrid(u, u, indexing="ij")
    L = lambda t: 2 * (1 - np.abs(t))  # noqa: E731
    B = lambda t: np.minimum(2 * b, L(t))  # noqa: E731
    k = h * h / (U * U + V * V + h * h) ** 2
    return float(np.sum(np.outer(w, w) * 0.25 * k * (L(U) * L(V) - B(U) * B(V))) / math.pi)


def square_momentum(a, h, n=64):
    """z-momentum per unit power from an a x a square to a coaxial parallel one
    at h: p = (1/(pi A)) int int h^3 / r^5 dA1 dA2 (2-D by differences)."""
    u, wu = gauss(n, 0.0, a)
    U, V = np.meshgrid(u, u)
    W = np.outer(wu, wu) * (a - U) * (a - V) * 4.0
    return float(np.sum(W * h ** 3 / (U * U + V * V + h * h) ** 2.5) / (math.pi * a * a))


def F(res, p, q):
    i, j = res["parts"].index(p), res["parts"].index(q)
    return res["F"][i][j], res["F_err"][i][j]


def main():
    exe = sys.argv[1]
    rep = Report("viewfactors", HERE)
    run = lambda name, *a: recoil(exe, "viewfactors", os.path.join(HERE, name), *a)  # noqa: E731
    tol = 5e-3  # 0.5 % relative on catalogue cases

    res = run("c11-parallel.xml")
    ref = c11(1.0, 0.6, 0.5)
    rep.check("C-11 parallel rectangles", "F_ab", ref, F(res, "a", "b")[0], tol * ref)
    rep.check("C-11 parallel rectangles", "reciprocity after", 0.0, res["reciprocity"]["after"], 1e-12)
    rep.check("C-11 parallel rectangles", "closure after", 0.0, res["closure"]["after"], 1e-12)

    res = run("c14-perpendicular.xml")
    ref = c14(1.0, 0.8, 0.5)
    rep.check("C-14 perpendicular", "F_ab", ref, F(res, "a", "b")[0], tol * ref)
    ref_ba = c14(1.0, 0.5, 0.8)
    rep.check("C-14 perpendicular", "F_ba", ref_ba, F(res, "b", "a")[0], tol * ref_ba)

    res = run("c41-disks.xml")
    ref = c41(0.5, 0.8, 0.6)
    rep.check("C-41 coaxial disks", "F_12", ref, F(res, "d1", "d2")[0], tol * ref)

    res = run("element-disk.xml")
    for part, a in (("on-axis", 0.0), ("off-axis", 0.4)):
        ref = element_to_disk(0.7, 0.5, a)
        quad = element_to_disk_quadrature(0.7, 0.5, a)
        rep.check("element to disk (%s)" % part, "formula vs quadrature", quad, ref, 1e-9 * ref,
                  "catalogue B-13 checked")
        rep.check("element to disk (%s)" % part, "F", ref, F(res, part, "disk")[0], tol * ref)

    # raw traced factors: after symmetrisation F_22 = 1 - A1/A2 holds by construction
    res = run("spheres.xml", "--raw")
    A1, A2 = res["area_m2"][0], res["area_m2"][1]
    rep.check("concentric spheres", "F_12", 1.0, F(res, "inner", "outer")[0], 1e-12, "exact")
    ref = 1 - A1 / A2
    rep.check("concentric spheres", "F_22 (raw)", ref, F(res, "outer", "outer")[0], tol * ref,
              "1 - A1/A2, tessellated areas; 1-(r1/r2)^2 = %.4f" % (1 - 0.16))

    res = run("sphere-interior.xml")
    Ac, Ar = res["area_m2"][0], res["area_m2"][1]
    for p, q, Aq in (("cap", "rest", Ar), ("rest", "cap", Ac), ("cap", "cap", Ac)):
        ref = Aq / (Ac + Ar)
        rep.check("sphere interior", "F_%s,%s" % (p, q), ref, F(res, p, q)[0], tol * ref,
                  "A_j / A_total")

    res = run("cylinders.xml")
    ref = crossed_cylinders(0.1, 0.3)
    rep.check("long parallel cylinders", "F_12", ref, F(res, "c1", "c2")[0], tol * ref,
              "crossed strings")

    res = run("blocked-disk.xml")
    ref = 1.0 / 2.0 - 0.04 / 0.29
    rep.check("element behind blocker", "F (exact)", ref, F(res, "element", "target")[0], tol * ref)

    res = run("blocked-squares.xml")
    ref = blocked_squares()
    rep.check("squares with blocker", "F (quadrature)", ref, F(res, "a", "b")[0], tol * ref)
    rep.check("squares with blocker", "unblocked C-11 - F", c11(1, 1, 1) - ref,
              c11(1, 1, 1) - F(res, "a", "b")[0], tol * ref, "shadow")

    res = run("momentum.xml")
    i = res["parts"].index("free")
    e = res["escape_momentum"][i]
    rep.check("momentum: free plate", "e_y (2/3 n, n = -y)", -2.0 / 3.0, e[1], 2e-3)
    rep.check("momentum: free plate", "|e_xz|", 0.0, math.hypot(e[0], e[2]), 2e-3)
    i = res["parts"].index("box")
    rep.check("momentum: closed box", "escape", 0.0, res["escape"][i], 1e-12, "exact to rounding")
    rep.check("momentum: closed box", "|e|", 0.0, float(np.linalg.norm(res["escape_momentum"][i])), 1e-15)
    i = res["parts"].index("emitter")
    ref = 2.0 / 3.0 - square_momentum(1.0, 0.5)
    rep.check("momentum: facing a black plate", "e_z", ref, res["escape_momentum"][i][2], tol * ref,
              "2/3 - p, quadrature")

    # convergence: C-11 against rays per face, error and estimated standard error
    ref = c11(1.0, 0.6, 0.5)
    rows, errs, sigs = [], [], []
    for rays in (100, 400, 1600, 6400):
        res = run("c11-parallel.xml", "--rays", rays)
        f, fe = F(res, "a", "b")
        errs.append(abs(f - ref))
        sigs.append(fe)
        rows.append((rays, "%.6f" % f, "%.2e" % (abs(f - ref) / ref), "%.2e" % (fe / ref)))
    rep.table("Convergence, C-11 (reference %.6f)" % ref,
              ["rays per face", "F_ab", "relative error", "relative standard error"], rows,
              key="viewfactors-convergence")
    # one run's error is a single draw (it may be lucky at 100 rays): judge the
    # standard error's fall and each error against its own sigma instead
    rep.check("convergence", "sigma(6400)/sigma(100)", 0.0, sigs[-1] / max(sigs[0], 1e-300), 0.15,
              "falls like N^-1/2 or faster (1/8)")
    for rays, e, sg in zip((100, 400, 1600, 6400), errs, sigs):
        rep.check("convergence", "|error| / sigma at %d rays" % rays, 0.0, e / sg, 3.0,
                  "within 3 sigma")
    return rep.write("Ray-traced exchange factors against catalogue formulas and quadratures "
                     "(default 1000 rays per face unless stated).")


if __name__ == "__main__":
    sys.exit(main())
