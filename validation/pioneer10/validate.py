#!/usr/bin/python3
"""Validation of the Pioneer 10 mission model (geometry/pioneer10.xml, issue #7).

The thermal-mode recoil along the spin axis at the model's epoch, beside the
anomaly (8.74 +- 1.33)e-10 m/s^2 of Anderson et al. (2002) and the published
thermal-recoil results (data.md).  The checks assert only what holds
independently of recoil's output:

  * the books: energy and momentum closure <= 1e-9, heat closure <= 1e-9, and
    the steady state: escaped infrared = internal power (to 1e-6);
  * the powers: the decay terms of the scene = the stated laws (four SNAP-19 at
    649 + 646 + 647 + 649 W, 87.7 yr; 155 W electrical, 24 yr), evaluated here
    at launch and at the epoch, = recoil's powers (to 1e-9);
  * the sanity bound |a_z| < W_total / (m c) (all the power in one beam);
  * the mesh: a_z within 1 % (plus 2 standard errors of the rays) between the
    scene's mesh-size and half of it (--full adds twice it to the table);
  * the start: with all electrical heat through the louvers (which stalled
    Newton from the former automatic guess) Newton converges from the
    per-part radiative balance without continuation, and the part emissions
    and the force agree with a run from a uniform 150 K to the sum of the
    two runs' heat tolerances (/ c for the force).
Sensitivities (tabulated, not asserted): the electrical heat all through the
louvers, the antenna back black, white or a mirror, the RTGs 0.3 m higher,
the mass 258 kg, the start and the end of the data span.

usage: validate.py RECOIL [--full] [--write] [--quick]
"""
import math
import os
import shutil
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.dirname(HERE))
from vlib import C_LIGHT, Report, recoil  # noqa: E402

SCENE = os.path.join(ROOT, "geometry", "pioneer10.xml")
FULL = "--full" in sys.argv
YEAR = 365.25 * 86400.0
ANOMALY, ANOMALY_ERR = 8.74e-10, 1.33e-10  # Anderson et al., PRD 65 (2002) 082004
RTG_LAUNCH = {"rtg1": 649.0, "rtg2": 646.0, "rtg3": 647.0, "rtg4": 649.0}  # W, data.md
HL_PU, HL_EL = 87.7 * YEAR, 24.0 * YEAR
W_EL0 = 155.0
BODY = ["bus-forward", "bus-sides", "bus-aft", "louvers", "science-compartment"]
TIMES = []
U = 1e-10


def run(label, exe, *args):
    t0 = time.monotonic()
    res = recoil(exe, *args)
    TIMES.append((label, time.monotonic() - t0))
    return res


def laws(t):
    """The stated power laws at t (s): per-RTG heat, W_elec."""
    w_el = W_EL0 * 2.0 ** (-t / HL_EL)
    return {k: v * 2.0 ** (-t / HL_PU) - w_el / 4 for k, v in RTG_LAUNCH.items()}, w_el


def scene_power(root, t):
    out = {}
    for p in root.findall("part"):
        pw = p.find("power")
        if pw is not None:
            out[p.get("name")] = sum(float(tm.get("power")) * 2.0 ** (-t / float(tm.get("half-life")))
                                     for tm in pw.findall("term"))
    return out


def powers_at(root, t):
    """--set arguments giving every part its scene power at time t (s)."""
    args = []
    for k, v in scene_power(root, t).items():
        args += ["--set", "part:%s/power=%.17g" % (k, v)]
    return args


def main():
    exe = sys.argv[1]
    rep = Report("pioneer10", HERE)
    root = ET.parse(SCENE).getroot()
    mass = float(root.find("spacecraft").get("mass"))
    t_ep = float(root.find("spacecraft").get("epoch"))

    # ---- powers -----------------------------------------------------------
    p0 = scene_power(root, 0.0)
    rep.check("powers", "launch: RTG thermal total (W)", sum(RTG_LAUNCH.values()),
              sum(p0[k] for k in RTG_LAUNCH) + sum(p0[b] for b in BODY), 1e-9 * 2591,
              "649+646+647+649 [D]")
    rep.check("powers", "launch: electrical (W)", W_EL0, sum(p0[b] for b in BODY), 1e-8 * W_EL0,
              "155 W [D]")
    rtg, w_el = laws(t_ep)
    base = run("thermal baseline", exe, "solve", SCENE)
    pw = {p["name"]: p["power_W"] for p in base["parts"]}
    for k in RTG_LAUNCH:
        rep.check("powers", "%s heat at the epoch (W)" % k, rtg[k], pw[k], 1e-9 * rtg[k],
                  "2^(-t/87.7 yr) law less W_elec/4")
    rep.check("powers", "W_elec at the epoch (W)", w_el, sum(pw[b] for b in BODY), 1e-9 * w_el,
              "155 W 2^(-t/24 yr)")
    w_tot = sum(pw.values())
    rep.check("powers", "W_total at the epoch (W)", sum(RTG_LAUNCH.values()) * 2 ** (-t_ep / HL_PU),
              w_tot, 1e-9 * w_tot, "2591 W 2^(-t/87.7 yr)")

    # ---- books and bounds ---------------------------------------------------
    def books(case, r):
        rep.check(case, "energy closure", 0.0, r["closure"]["energy"], 1e-9)
        rep.check(case, "momentum closure", 0.0, r["closure"]["momentum"], 1e-9)
        rep.check(case, "heat closure", 0.0, r["closure"]["heat"], 1e-9)
        rep.check(case, "escaped / internal - 1", 0.0,
                  r["energy"]["escaped_W"] / r["heat"]["internal_W"] - 1.0, 1e-6, "steady state")
        bound = r["heat"]["internal_W"] / (mass * C_LIGHT)
        a = r["acceleration_m_s2"][2]
        rep.check(case, "|a_z| < W_total/(m c)", 1.0, 1.0 if abs(a) < bound else 0.0, 0.0,
                  "|a_z| = %.3g, bound %.3g m/s^2" % (abs(a), bound))

    books("baseline", base)
    az = base["acceleration_m_s2"][2]
    err = base["force_err_N"][2] / mass

    # ---- sensitivities ------------------------------------------------------
    sens = []

    def add(label, r, scale=1.0):
        a, e = r["acceleration_m_s2"][2] * scale, r["force_err_N"][2] / mass * scale
        sens.append((label, "%.2f ± %.2f" % (a / U, e / U), "%.0f %%" % (100 * a / ANOMALY)))
        return a

    add("baseline (epoch %.1f yr, %.0f kg)" % (t_ep / YEAR, mass), base)
    louv = ["--set", "part:louvers/power=%.17g" % w_el]
    for b in BODY:
        if b != "louvers":
            louv += ["--set", "part:%s/power=0" % b]
    # The former automatic guess left KINSOL's line search stalled at the unpowered, nearly
    # adiabatic walls (~64 K; issue 12): the per-part radiative balance (theory (Eq. H15)) starts
    # Newton close enough, and --no-continuation holds it to that.  The same steady state from
    # a uniform 150 K: the part emissions and the force agree to the solver's tolerance.
    case = "all W_elec via louvers"
    r = run("electrical heat through the louvers", exe, "solve", SCENE, *louv, "--no-continuation")
    books(case, r)
    add("all electrical heat through the louvers", r)
    rep.check(case, "Newton from the part balance", 1.0,
              1.0 if (r["steady"]["start"], r["steady"]["guess"]) == ("guess", "part-balance")
              else 0.0, 0.0, "%d Newton iterations" % r["newton"]["iterations"])
    r150 = run("louvers, from 150 K", exe, "solve", SCENE, *louv, "--guess", 150)
    tol = r["newton"]["tolerance_W"] + r150["newton"]["tolerance_W"]
    for p, q in zip(r["parts"], r150["parts"]):
        rep.check(case, "%s emitted (W) vs from 150 K" % p["name"], q["emitted_W"], p["emitted_W"],
                  tol, "sum of the two heat tolerances")
    for d in range(3):
        rep.check(case, "force_%s (N) vs from 150 K" % "xyz"[d], r150["force_N"][d],
                  r["force_N"][d], tol / C_LIGHT, "heat tolerances / c")
    for lab, kd, ks in (("antenna back black", 0.0, 0.0), ("antenna back white (k_d 0.8)", 0.8, 0.0),
                        ("antenna back mirror (k_s 0.9)", 0.0, 0.9)):
        r = run(lab, exe, "solve", SCENE, "--set", "material:antenna-back/specular=0",
                "--set", "material:antenna-back/diffuse=%g" % kd,
                "--set", "material:antenna-back/specular=%g" % ks)
        books(lab, r)
        add(lab, r)
    # the RTGs 0.3 m higher (their axes at z = +0.12 m, nearer the dish's rim plane)
    sub = ET.parse(SCENE)
    for p in sub.getroot().findall("part"):
        if p.get("name").startswith("rtg"):
            c = p.find("cylinder")
            x, y, z = [float(v) for v in c.get("translate").split()]
            c.set("translate", "%.9g %.9g %.9g" % (x, y, z + 0.3))
    tmp = os.path.join(tempfile.mkdtemp(prefix="recoil-pioneer-"), "rtg-higher.xml")
    sub.write(tmp)
    r = run("RTGs 0.3 m higher", exe, "solve", tmp)
    books("RTGs 0.3 m higher", r)
    add("RTG axes 0.3 m higher (z = +0.12 m)", r)
    shutil.rmtree(os.path.dirname(tmp), ignore_errors=True)
    add("mass 258 kg (launch)", base, mass / 258.0)
    for lab, t in (("start of the data span, 1987.0 (14.8 yr)", 14.83 * YEAR),
                   ("end of the data span, 1998.5 (26.3 yr)", 26.33 * YEAR)):
        r = run(lab, exe, "solve", SCENE, *powers_at(root, t))
        books(lab, r)
        add(lab, r)

    # ---- mesh ---------------------------------------------------------------
    e0 = float(root.find("mesh-size").get("max-edge"))
    conv = [("%.3f" % e0, base["facets"], "%.3f ± %.3f" % (az / U, err / U), "%.1f" % TIMES[0][1])]
    for e in ((e0 / 2, 2 * e0) if FULL else (e0 / 2,)):
        r = run("mesh %.3f" % e, exe, "solve", SCENE, "--max-edge", e)
        a, s = r["acceleration_m_s2"][2], r["force_err_N"][2] / mass
        conv.append(("%.3f" % e, r["facets"], "%.3f ± %.3f" % (a / U, s / U), "%.1f" % TIMES[-1][1]))
        if e < e0:
            rep.check("convergence", "a_z at %.3f m vs %.3f m" % (e, e0), az, a,
                      0.01 * abs(az) + 2 * math.hypot(err, s), "1 % + 2 sigma of the rays")

    # ---- tables -------------------------------------------------------------
    rep.table("Pioneer 10: thermal recoil along the spin axis (1e-10 m/s^2, sunward > 0; ± 1 "
              "standard error of the rays) and its share of the anomaly",
              ["case", "a_z", "of the anomaly"], sens, key="pioneer10-az")
    rep.table("Beside the anomaly and the published thermal-recoil results (data.md)",
              ["source", "a_z", "note"],
              [("Anderson et al., PRD 65 (2002) 082004", "8.74 ± 1.33", "the anomaly, sunward"),
               ("this model, thermal mode", "%.2f ± %.2f" % (az / U, err / U),
                "%.0f %% of the anomaly" % (100 * az / ANOMALY)),
               ("Rievers & Lämmerzahl, Ann. Phys. 523 (2011) 439", "n/a",
                "thermal recoil explains the anomaly to within about 11.5 % (Rievers' thesis)"),
               ("Turyshev et al., PRL 108 (2012) 241101", "n/a",
                "no statistically significant anomaly remains after the thermal recoil"),
               ("Francisco et al. 2012", "n/a", "the same conclusion (pointlike method, Phong)")],
              key="pioneer10-published")
    parts = [(p["name"], "%.2f" % p["power_W"], "%.1f" % p["temperature_K"], "%.2f" % p["emitted_W"],
              "%.2f" % p["absorbed_W"], "%.3f" % (p["force_N"][2] / mass / U)) for p in base["parts"]]
    rep.table("Baseline by part: a_z of the force on each part (its emission's recoil and the "
              "momentum it absorbs or reflects), 1e-10 m/s^2",
              ["part", "power W", "T K", "emitted W", "absorbed W", "a_z"], parts, key="pioneer10-parts")
    rep.table("Mesh (thermal a_z, 1000 rays per face)", ["max-edge m", "facets", "a_z (1e-10 m/s^2)",
                                                          "wall s"], conv, key="pioneer10-mesh")
    rep.table("Wall time per run (s)", ["run", "s"], [(k, "%.1f" % v) for k, v in TIMES],
              key="pioneer10-times")
    intro = INTRO.format(az=az / U, err=err / U, share=100 * az / ANOMALY, t=t_ep / YEAR,
                         w_el=w_el, w_rtg=sum(rtg.values()), mass=mass)
    return rep.write(intro)


INTRO = """\
`geometry/pioneer10.xml`: the 2.74 m dish (0.46 m deep), the hexagonal
equipment compartment with its science compartment and the louver patch at
the aft end, four SNAP-19 RTGs in pairs on two booms at 120 deg, every
unsourced dimension marked as an assumption in the file.  Epoch {t:.1f} yr
after launch (the middle of Anderson et al.'s data span): RTG heat
{w_rtg:.1f} W, electrical {w_el:.1f} W; m = {mass:.0f} kg.

Thermal mode gives a_z = ({az:.2f} ± {err:.2f}) × 1e-10 m/s^2 sunward,
{share:.0f} % of the anomaly (8.74 ± 1.33) × 1e-10.  The published
finite-element analyses (Rievers & Lämmerzahl 2011; Turyshev et al. 2012)
and the pointlike analysis of Francisco et al. (2012) find that the thermal
recoil accounts for all of it within the uncertainties.  Our model falls
short where it is least known, and the sensitivity table says by how much
each assumption moves it: where the electrical heat leaves the bus (all
through the aft louvers adds most), the optics of the antenna's back (the
surface that turns the RTGs' heat sunward), the RTGs' height relative to
the dish (the fraction of their heat that reaches it), and the mass.  The
radio beam (~8 W, anti-sunward) and sunlight are not modelled."""


if __name__ == "__main__":
    sys.exit(main())
