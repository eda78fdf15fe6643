#!/usr/bin/python3
"""The seed paper's Monte Carlo study (its Table "MCparameters", 1e5 samples)
in three forms, beside the paper's result a_z = 3.01e-9 +- 1.63e-10 (1 sigma):

  study-paper-formulas.xml  paper mode: the paper's coefficient formulas
                            (docs/theory.md P1-P7) sampled directly;
  study-paper.xml           our finite-element Cassini model, emission mode;
  study-paper-thermal.xml   the same in thermal mode (covers re-emit).

The finite-element studies use the quadratic surrogate (theory S1-S2) and
report its error on exact check samples.  Checks (independent references):
  * paper mode: the sample mean and standard deviation against the exact
    moments of the formulas computed here (a_z is linear in kd1, ks1,
    W_bottom and bilinear in W_top x (kd5, ks5); the 0.4 % of draws with
    kd1 + ks1 > 1 that the study redraws are excluded by quadrature), within
    4 standard errors;
  * paper mode against the paper's 3.01e-9 / 1.63e-10: within 3.5 % (its
    table and Monte Carlo lie 2.0-3.2 % below its own printed formulas,
    docs/theory.md section 8: reported, not hidden);
  * the surrogate's largest error on the check samples below 0.5 sigma of
    the output (so the distribution is not distorted), for both FE modes.

usage: study_paper.py RECOIL [--write] [--out DIR]
  --out DIR   keep the sample CSVs there (default: a temporary folder); the
              emission-mode CSV feeds the report's histogram
  --write     regenerate validation/cassini/STUDY.md
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from vlib import C_LIGHT, Report  # noqa: E402

PAPER_MEAN, PAPER_SD = 3.01e-9, 1.63e-10
M, T_YR = 4591.0, 4.75


def exact_paper_moments():
    """Mean and sd of a_z of (Eqs. P1–P7) over Table MCparameters, with the
    draws that recoil redraws (kd1 outside [0, 1], kd1 + ks1 > 1) removed:
    the RTG term X = 0.159 kd1 + 0.193 ks1 is integrated over the allowed
    (kd1, ks1) region by Gauss-Legendre quadrature (ks1 in [0, 0.2], kd1 in
    [0, 1 - ks1] under the normal density); the other parameters are
    independent of it and of each other."""
    import numpy as np
    w1 = (13000.0 * 2.0 ** (-T_YR / 87.7) - 878.0 * 2.0 ** (-T_YR / 17.1)) / 3.0
    s = 1.0 / (C_LIGHT * M)
    xs, ws = np.polynomial.legendre.leggauss(64)
    ks = 0.1 + 0.1 * xs          # [0, 0.2]
    wks = 0.1 * ws / 0.2         # uniform density 1 / 0.2
    xd, wd = np.polynomial.legendre.leggauss(400)
    mass = m1 = m2 = 0.0
    for k, wk in zip(ks, wks):
        hi = 1.0 - k
        kd = 0.5 * hi * (xd + 1.0)
        w = 0.5 * hi * wd * np.exp(-0.5 * ((kd - 0.6) / 0.1) ** 2) / (0.1 * math.sqrt(2 * math.pi))
        x = 0.159 * kd + 0.193 * k
        mass += wk * w.sum()
        m1 += wk * (w * x).sum()
        m2 += wk * (w * x * x).sum()
    ex, vx = m1 / mass, m2 / mass - (m1 / mass) ** 2
    ukd5, vkd5 = 0.3, 0.6 ** 2 / 12
    uks, vks = 0.1, 0.2 ** 2 / 12
    uwt, vwt = 47.2, 94.4 ** 2 / 12
    uwb, vwb = 121.0, 242.0 ** 2 / 12
    g_mean = -2.0 / 3.0 + 0.492 + 0.387 * ukd5 + 0.236 * uks
    g_var = 0.387 ** 2 * vkd5 + 0.236 ** 2 * vks
    mean = s * (3 * w1 * (0.240 + ex) + uwt * g_mean + 2.0 / 3.0 * uwb)
    var = s * s * ((3 * w1) ** 2 * vx
                   + (g_var + g_mean ** 2) * (vwt + uwt ** 2) - g_mean ** 2 * uwt ** 2
                   + (2.0 / 3.0) ** 2 * vwb)
    return mean, math.sqrt(var)


def main():
    recoil = sys.argv[1]
    out = None
    if "--out" in sys.argv:
        out = sys.argv[sys.argv.index("--out") + 1]
        os.makedirs(out, exist_ok=True)
    tmp = tempfile.TemporaryDirectory()
    where = out or tmp.name
    rep = Report("cassini-study", HERE, results="STUDY.md")
    rows = []
    res = {}
    for key, f in (("paper mode", "study-paper-formulas.xml"), ("FE emission", "study-paper.xml"),
                   ("FE thermal", "study-paper-thermal.xml")):
        csv = os.path.join(where, f.replace(".xml", ".csv"))
        t0 = time.time()
        p = subprocess.run([recoil, "study", os.path.join(HERE, f), "--json", "--csv", csv],
                           capture_output=True, text=True, timeout=3600)
        wall = time.time() - t0
        if p.returncode != 0:
            rep.check(key, "run", 0, 1, 0, "exit %d: %s" % (p.returncode, p.stderr.strip()))
            continue
        js = json.loads(p.stdout)
        az = js["outputs"]["acceleration_z_m_s2"]
        res[key] = (js, az)
        sur = js.get("surrogate")
        serr = sur["max_abs_error"]["acceleration_z_m_s2"] if sur else float("nan")
        rows.append((key, "%.4e" % az["mean"], "%.1e" % az["mean_error"], "%.4e" % az["std"],
                     "[%.3e, %.3e]" % (az["mean"] - 2 * az["std"], az["mean"] + 2 * az["std"]),
                     "%+.1f %%" % (100 * (az["mean"] / PAPER_MEAN - 1)),
                     "%+.1f %%" % (100 * (az["std"] / PAPER_SD - 1)),
                     "%.2e (%.2f sigma)" % (serr, serr / az["std"]) if sur else "exact",
                     "%.1f s" % wall))
        if sur:
            rep.check(key, "surrogate max error / sigma", 0.0, serr / az["std"], 0.5,
                      "%d check samples, %d design solves" % (sur["check_samples"],
                                                              sur["design_evaluations"]))
    if "paper mode" in res:
        js, az = res["paper mode"]
        m, sd = exact_paper_moments()
        rep.check("paper mode", "a_z mean vs exact moments", m, az["mean"],
                  4 * az["mean_error"], "the redrawn kd1 + ks1 > 1 excluded by quadrature")
        rep.check("paper mode", "a_z sigma vs exact moments", sd, az["std"], 4 * az["std_error"])
        rep.check("paper mode", "a_z mean vs the paper", PAPER_MEAN, az["mean"], 0.035 * PAPER_MEAN,
                  "its table lies 2.0-3.2 % below its formulas")
        rep.check("paper mode", "a_z sigma vs the paper", PAPER_SD, az["std"], 0.035 * PAPER_SD)
    rep.table("The paper's Monte Carlo study (1e5 samples, a_z in m/s^2; the paper: mean "
              "3.01e-9, sigma 1.63e-10)",
              ["study", "mean", "mean error", "sigma", "2-sigma interval", "mean vs paper",
               "sigma vs paper", "surrogate error (max, check samples)", "wall time"],
              rows, key="cassini-study")
    intro = ("The seed paper's Monte Carlo study: its six parameters (Table MCparameters) "
             "sampled 1e5 times with `recoil study`, in paper mode (the paper's own formulas) and "
             "on our finite-element Cassini model in emission and thermal modes (quadratic "
             "surrogate, error measured on exact check samples). Paper mode lands 2.8 % above "
             "the paper's mean, the same offset as between the paper's printed formulas and its "
             "own scenario table (docs/theory.md section 8); the finite-element model's lower "
             "a_z is explained in RESULTS.md (the cover geometry and the fraction of RTG power "
             "it intercepts are assumptions). Histogram: validation/report/cassini-az-histogram.png.")
    return rep.write(intro)


if __name__ == "__main__":
    sys.exit(main())
