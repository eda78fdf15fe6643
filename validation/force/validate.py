#!/usr/bin/python3
"""Validation of the emission-mode force (recoil solve --mode emission).

Every reference below is computed here from a closed-form result or a
Gauss-Legendre quadrature written in this file (docs/theory.md, section 6),
never from recoil's output.  Tolerances are stated per case; the momentum
and energy closures must be <= 1e-9 on every case.

usage: validate.py RECOIL [--write]   (--write regenerates RESULTS.md)
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from vlib import C_LIGHT, Report, gauss, recoil  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
MESH_RAYS = 32000  # rays per face of the mesh-error case (its differences over the ray noise)


def square_exchange(a, h, n=64):
    """View factor F and z-momentum p (per unit emitted power) between two
    coaxial parallel a x a squares at distance h, from
      F = (1/(pi A)) int int h^2 / r^4 dA1 dA2,  p = (1/(pi A)) int int h^3 / r^5,
    reduced to 2-D with int_0^a int_0^a f(x1 - x2) = int_{-a}^{a} (a - |u|) f(u) du."""
    u, wu = gauss(n, 0.0, a)
    U, V = np.meshgrid(u, u)
    W = np.outer(wu, wu) * (a - U) * (a - V) * 4.0  # four quadrants
    r2 = U * U + V * V + h * h
    A = a * a
    F = np.sum(W * h * h / r2**2) / (math.pi * A)
    p = np.sum(W * h**3 / r2**2.5) / (math.pi * A)
    return F, p


def diffuse_return(a, h, n=32):
    """For a perfectly diffuse receiver (rho_d = 1) over a uniform black
    emitter, both a x a at distance h: the receiver's irradiance is
    (W/A) g(x2), g(x2) = int_{A1} cos th1 cos th2 / (pi r^2) dA1 (the point
    view factor from x2 to the emitter), it re-emits all of it, and the
    emitter absorbs back (per unit W)
      Q = (1/A) int_{A2} g^2 dA2   with z-momentum   P = (1/A) int_{A2} g m dA2,
    m(x2) = int_{A1} cos th1 cos th2 / (pi r^2) (h / r) dA1.
    Nested tensor Gauss-Legendre (smooth integrands: r >= h)."""
    x, w = gauss(n, -a / 2, a / 2)
    X1, Y1 = np.meshgrid(x, x, indexing="ij")
    W1 = np.outer(w, w)
    Q = P = 0.0
    for i in range(n):
        for j in range(n):
            r2 = (X1 - x[i]) ** 2 + (Y1 - x[j]) ** 2 + h * h
            g = np.sum(W1 * h * h / (math.pi * r2 * r2))
            m = np.sum(W1 * h ** 3 / (math.pi * r2 ** 2.5))
            Q += w[i] * w[j] * g * g
            P += w[i] * w[j] * g * m
    return Q / (a * a), P / (a * a)


def mirror_reference():
    """Escape momentum per unit power of a point Lambertian emitter at the
    origin (normal +x) in front of a finite mirror: the rectangle
    x = (1,0,0) + s (1,0,1)/sqrt2 + t (0,1,0), |s|, |t| <= 100, normal
    n = (-1,0,1)/sqrt2.  Rays meeting the mirror leave with
    omega' = omega - 2 (omega.n) n, so
      e = (2/3) x + (1/pi) int_mirror cos(th_e) cos(th_m) / r^2 (omega' - omega) dA,
    over the part of the mirror in front of the emitter (s > -sqrt 2), by
    composite Gauss-Legendre on intervals graded towards the foot point."""
    s2 = math.sqrt(2.0)
    n = np.array([-1.0, 0.0, 1.0]) / s2
    es = np.array([1.0, 0.0, 1.0]) / s2
    # intervals in s (cut where the mirror passes behind the emitter) and t
    edges_s = [-s2, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 100.0]
    edges_t = [-100.0, -64.0, -32.0, -16.0, -8.0, -4.0, -2.0, -1.0, -0.5, 0.0,
               0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 100.0]

    def nodes(edges, k=24):
        xs, ws = [], []
        for a, b in zip(edges[:-1], edges[1:]):
            x, w = gauss(k, a, b)
            xs.append(x)
            ws.append(w)
        return np.concatenate(xs), np.concatenate(ws)

    S, WS = nodes(edges_s)
    T, WT = nodes(edges_t)
    SS, TT = np.meshgrid(S, T, indexing="ij")
    W = np.outer(WS, WT)
    P = np.stack([1.0 + SS * es[0], TT, SS * es[2]], axis=-1)  # points on the mirror
    r = np.linalg.norm(P, axis=-1)
    om = P / r[..., None]
    cos_e = om[..., 0]
    cos_m = -(om @ n)
    wgt = np.where(cos_e > 0, cos_e * cos_m / r**2, 0.0) * W / math.pi
    dot = om @ n
    omp = om - 2.0 * dot[..., None] * n
    return np.array([2.0 / 3.0, 0.0, 0.0]) + np.sum(wgt[..., None] * (omp - om), axis=(0, 1))


def closures(rep, case, res):
    rep.check(case, "energy closure", 0.0, res["closure"]["energy"], 1e-9)
    rep.check(case, "momentum closure", 0.0, res["closure"]["momentum"], 1e-9)


def main():
    exe = sys.argv[1]
    rep = Report("force", HERE)
    W = 100.0
    Wc = W / C_LIGHT

    # 1. Lambertian plate: F = -(2/3) W/c n (Eq. 9), zero torque about its centre.
    res = recoil(exe, "solve", "--mode", "emission", os.path.join(HERE, "plate.xml"))
    rep.check("plate", "F_z (N)", -2.0 / 3.0 * Wc, res["force_N"][2], 2e-3 * 2 / 3 * Wc,
              "tol 0.2 %")
    rep.check("plate", "|F_xy| (N)", 0.0, math.hypot(*res["force_N"][:2]), 2e-3 * 2 / 3 * Wc)
    rep.check("plate", "|torque| (N m)", 0.0, float(np.linalg.norm(res["torque_Nm"])),
              1e-3 * 2 / 3 * Wc * 0.5, "0.1 % of F x half-size")
    closures(rep, "plate", res)

    # 2. Closed or convex bodies emitting uniformly: zero force to 5 standard errors.
    for name in ("sphere", "box", "cylinder"):
        res = recoil(exe, "solve", "--mode", "emission", os.path.join(HERE, name + ".xml"))
        for d, axis in enumerate("xyz"):
            sig = res["force_err_N"][d]
            rep.check(name, "F_%s (N)" % axis, 0.0, res["force_N"][d], 5 * sig + 1e-6 * Wc,
                      "5 sigma")
        closures(rep, name, res)

    # 3. Plate facing a parallel plate: black, perfectly diffuse, perfectly specular.
    a, h = 1.0, 0.5
    F12, p1 = square_exchange(a, h)
    _, p2 = square_exchange(a, 2 * h)
    Q_back, P_back = diffuse_return(a, h)
    refs = {
        # recoil -(2/3) plus the momentum p absorbed by the receiver
        "black": -(2.0 / 3.0 - p1),
        # ... plus the receiver's diffuse re-emission of F12 W (recoil +(2/3) F12)
        # and the momentum P_back of the part the black emitter absorbs back
        "diffuse": -2.0 / 3.0 + p1 + 2.0 / 3.0 * F12 - P_back,
        # mirror: escape momentum 2/3 - 2 p(h) + p(2h) (rays to the emitter's image)
        "specular": -(2.0 / 3.0 - 2 * p1 + p2),
    }
    rep.check("parallel (quadrature)", "view factor F12", 0.41525, F12, 5e-5,
              "catalogue C-11, X = Y = 2")
    for kind, ref in refs.items():
        res = recoil(exe, "solve", "--mode", "emission",
                     os.path.join(HERE, "parallel-%s.xml" % kind))
        rep.check("parallel-" + kind, "F_z (N)", ref * Wc, res["force_N"][2], 5e-3 * abs(ref) * Wc,
                  "tol 0.5 %")
        closures(rep, "parallel-" + kind, res)
        if kind == "diffuse":
            rep.check("parallel-diffuse", "absorbed (W)", Q_back * W, res["energy"]["absorbed_W"],
                      5e-3 * Q_back * W, "tol 0.5 %")
        if kind == "black":
            rep.check("parallel-black", "absorbed (W)", F12 * W, res["energy"]["absorbed_W"],
                      5e-3 * F12 * W, "tol 0.5 %")

    # 4. Mirror at 45 degrees in front of a small emitter.
    e = mirror_reference()
    res = recoil(exe, "solve", "--mode", "emission", os.path.join(HERE, "mirror45.xml"))
    Wm = 1.0 / C_LIGHT
    for d, axis in enumerate("xyz"):
        rep.check("mirror45", "F_%s (N)" % axis, -e[d] * Wm, res["force_N"][d],
                  5e-3 * np.linalg.norm(e) * Wm, "tol 0.5 % of |F|")
    closures(rep, "mirror45", res)

    # 5. Concentric spheres: radiosity with inter-reflections (Eq. 11) against the
    #    two-surface balance, F12 = 1, F21 = A1/A2, F22 = 1 - A1/A2 (Siegel & Howell):
    #    J1 = E1 + rho1 J2,  J2 = rho2 (A1 J1 + A2 F22 J2) / A2.
    res = recoil(exe, "solve", "--mode", "emission", os.path.join(HERE, "spheres.xml"))
    A1, A2 = res["parts"][0]["area_m2"], res["parts"][1]["area_m2"]
    r1, r2 = 0.4, 0.7
    E1 = W / A1
    F22 = 1 - A1 / A2
    M = np.array([[1.0, -r1], [-r2 * A1 / A2, 1.0 - r2 * F22]])
    J1, J2 = np.linalg.solve(M, [E1, 0.0])
    Q1 = (1 - r1) * J2 * A1  # absorbed by the inner sphere: eps1 H1 A1, H1 = J2
    Q2 = (1 - r2) * (A1 * J1 + A2 * F22 * J2)  # by the outer one
    rep.check("spheres", "absorbed inner (W)", Q1, res["parts"][0]["absorbed_W"], 5e-3 * Q1,
              "tol 0.5 %")
    rep.check("spheres", "absorbed outer (W)", Q2, res["parts"][1]["absorbed_W"], 5e-3 * Q2,
              "tol 0.5 %")
    rep.check("spheres", "escaped (W)", 0.0, res["energy"]["escaped_W"], 1e-9 * W, "closed")
    closures(rep, "spheres", res)

    # 6. Isothermal closed enclosure, arbitrary reflectances: zero force, all absorbed.
    res = recoil(exe, "solve", "--mode", "emission", os.path.join(HERE, "enclosure.xml"))
    em = res["energy"]["emitted_W"]
    rep.check("enclosure", "|F| (N)", 0.0, float(np.linalg.norm(res["force_N"])),
              1e-12 * em / C_LIGHT, "exact: nothing escapes")
    rep.check("enclosure", "absorbed/emitted", 1.0, res["energy"]["absorbed_W"] / em, 1e-9)
    closures(rep, "enclosure", res)

    # 7. Coefficients: at (k_d, k_s) = (0.4, 0.1) the force per watt is linear in
    #    both (one reflection), so a + b k_d + c k_s must predict a solve at (0.6, 0.2).
    res = recoil(exe, "solve", "--mode", "emission", os.path.join(HERE, "coeff-0.4-0.1.xml"), "--coefficients",
                 "receiver")
    co = res["parts"][0]["coefficients"]
    far = recoil(exe, "solve", "--mode", "emission", os.path.join(HERE, "coeff-0.6-0.2.xml"))
    Wc1 = 1.0 / C_LIGHT
    fmag = float(np.linalg.norm(far["parts"][0]["force_per_W"]))
    for d, axis in enumerate("xyz"):
        pred = (co["a"][d] + co["b_kd"][d] * 0.6 + co["c_ks"][d] * 0.2) * Wc1
        rep.check("coefficients", "F/W_%s at (0.6, 0.2)" % axis, far["force_N"][d] / 100.0, pred,
                  5e-3 * fmag, "predicted from (0.4, 0.1); tol 0.5 % of |F/W|")

    # 8. The PCG fallback (a factor memory limit of 1 byte) gives the CHOLMOD answer.
    a = recoil(exe, "solve", os.path.join(HERE, "parallel-diffuse.xml"), "--mode", "emission")
    b = recoil(exe, "solve", os.path.join(HERE, "parallel-diffuse.xml"), "--mode", "emission",
               "--radiosity-memory", 1)
    rep.check("PCG fallback", "solver is pcg", 1.0, float(b["radiosity_solver"] == "pcg"), 0.0,
              b["radiosity_note"][:40])
    rep.check("PCG fallback", "F_z PCG vs CHOLMOD (N)", a["force_N"][2], b["force_N"][2],
              1e-9 * abs(a["force_N"][2]))

    # 9. Discretisation error (--mesh-error, docs/theory.md section 11) on the
    #    diffuse receiver at the default 0.1 m mesh, where the piecewise-constant
    #    radiosity of the receiver errs by O(h^2).  The true error is F_z(h) - the
    #    quadrature reference; the Richardson estimate must lie within 0.5x-2x
    #    of it and the extrapolated value must be closer to the reference.
    #    MESH_RAYS rays per face resolve the mesh differences over the ray noise.
    ref = refs["diffuse"] * Wc
    mscene = os.path.join(HERE, "parallel-diffuse-mesh.xml")
    two = recoil(exe, "solve", "--mode", "emission", mscene, "--rays", MESH_RAYS, "--mesh-error")
    three = recoil(exe, "solve", "--mode", "emission", mscene, "--rays", MESH_RAYS, "--mesh-error",
                   "--max-edge", 0.05, "--mesh-levels", 3)

    def mesh_checks(case, res):
        me = res["mesh_error"]["force_N"]
        f, est, ext = res["force_N"][2], me["error"][2], me["extrapolated"][2]
        true = f - ref
        rep.check(case, "resolved (1 = yes)", 1.0, float(est is not None), 0.0, me["kind"][2])
        if est is None:
            return
        rep.check(case, "estimate / true error", 1.25, est / true, 0.75, "within 0.5x-2x")
        rep.check(case, "|extrapolated - ref| < |F_z - ref|", 1.0,
                  float(abs(ext - ref) < abs(f - ref)), 0.0,
                  "%.2e < %.2e N" % (abs(ext - ref), abs(f - ref)))

    mesh_checks("mesh error, 0.1 m, 2 levels", two)
    mesh_checks("mesh error, 0.05 m, 3 levels", three)
    me3 = three["mesh_error"]["force_N"]
    rep.check("mesh error, 0.05 m, 3 levels", "observed order", 2.0, me3["order"][2], 0.5,
              "h^2 expected")
    est_at = {0.05: me3["error"][2], 0.1: two["mesh_error"]["force_N"]["error"][2]}
    rows = []
    for k, e in enumerate((0.05, 0.1, 0.2)):
        f = me3["levels"][k][2]
        sig = me3["ray_sigma"][k][2]
        est = est_at.get(e)
        rows.append(("%.2f" % e, three["mesh_error"]["facets"][k], "%.6e" % f,
                     "%+.2e" % ((f - ref) / abs(ref)), "%.2e" % (sig / abs(ref)),
                     "%+.2e" % (est / abs(ref)) if est is not None else "",
                     "%.2f" % (est / (f - ref)) if est is not None else ""))
    rep.table("Mesh convergence, parallel-diffuse F_z (reference %.6e N, %d rays per face; "
              "estimate: --mesh-error at that mesh, 3 levels at 0.05 m (observed order %.2f), "
              "2 levels at 0.1 m (formal order 2))" % (ref, MESH_RAYS, me3["order"][2]),
              ["max-edge m", "facets", "F_z (N)", "relative error", "relative ray sigma",
               "estimated relative error", "estimate / error"], rows, key="force-mesh-error")

    # Convergence: the black parallel case against rays per face.
    rows = []
    ref = refs["black"] * Wc
    errs = []
    for rays in (100, 400, 1600, 6400):
        res = recoil(exe, "solve", "--mode", "emission", os.path.join(HERE, "parallel-black.xml"), "--rays", rays)
        err = abs(res["force_N"][2] - ref)
        errs.append(err)
        rows.append((rays, "%.6e" % res["force_N"][2], "%.2e" % (err / abs(ref)),
                     "%.2e" % (res["force_err_N"][2] / abs(ref))))
    rep.table("Convergence, parallel-black F_z (reference %.6e N)" % ref,
              ["rays per face", "F_z (N)", "relative error", "relative standard error"], rows)
    # the error must fall at least like N^-1/2 over the 64x range (factor 8), with slack 2
    rep.check("convergence", "error(6400)/error(100)", 0.0, errs[-1] / errs[0], 2.0 / 8.0,
              "must fall like N^-1/2 or faster")
    return rep.write("Emission-mode force, torque and closures "
                     "(scenes in this folder; derivations in validate.py).")


if __name__ == "__main__":
    sys.exit(main())
