#!/usr/bin/python3
"""Validation of recoil's error bars: do the printed standard errors cover
the truth, and are the estimators unbiased?

The cases are those of tests/trace/test_trace_coverage.c (its header states
the scenes and the references, all computed in the test itself: the
quadrature of two opposed squares behind a blocking strip, Howell C-11 for
the inside of a cube, and the Gauss quadrature of the exact discrete model
of a reflecting emitter facing a reflecting square for the force and the
torque). The suite runs them with 20 seeds; this area runs them with 200
seeds at 256 rays per face and 100 seeds at 1024, and checks for each value:
  - coverage: the fraction of seeds whose error is below 2 printed sigma,
    against the normal 95.4 %, within 7 points (3 binomial standard errors
    at 200 seeds);
  - unbiasedness: the mean error over the seeds within 3 of its standard
    errors;
  - honesty of sigma: the mean printed sigma over the scatter of the values
    between 0.8 and 1.25 (the scatter's own uncertainty is ~5 %).

On the built-in Cassini model (recoil solve, both modes, 12 seeds; run
with --write or --full, or by validation/report.py, not in the test suite:
about 24 solves) there is no exact value, so only the printed sigma of the
acceleration is compared with the scatter of the values over the seeds
(between 0.5 and 1.6: with 12 seeds the scatter itself is uncertain by
about 21 %).

usage: validate.py RECOIL [--write] [--full]  (the test program is found in
the build tree of RECOIL: BUILD/tests/trace/test_trace_coverage)
"""
import os
import re
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from vlib import Report, recoil  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
LINE = re.compile(r"^\s+(?P<case>\S.*?)\s+exact (?P<exact>\S+)\s+coverage\(2 sigma\)\s+"
                  r"(?P<cov>[\d.]+) %\s+mean error (?P<mean>\S+) \((?P<se>\S+) s\.e\.\)\s+"
                  r"sigma/scatter (?P<ratio>\S+)")


def run(prog, seeds, rays):
    out = subprocess.run([prog, str(seeds), str(rays)], capture_output=True, text=True,
                         timeout=3600)
    rows = []
    for line in out.stdout.splitlines():
        m = LINE.match(line)
        if m:
            rows.append({k: (m.group(k) if k == "case" else float(m.group(k)))
                         for k in ("case", "exact", "cov", "mean", "se", "ratio")})
    if not rows:
        raise RuntimeError("%s printed no coverage lines:\n%s%s" % (prog, out.stdout, out.stderr))
    return rows


def main():
    exe = os.path.abspath(sys.argv[1])
    build = os.path.dirname(os.path.dirname(os.path.dirname(exe)))
    prog = os.path.join(build, "tests", "trace", "test_trace_coverage")
    rep = Report("coverage of the error bars", HERE)
    table = []
    for seeds, rays in ((200, 256), (100, 1024)):
        for r in run(prog, seeds, rays):
            tag = "%s (%d seeds, %d rays)" % (r["case"], seeds, rays)
            binom = 3.0 * (0.954 * 0.046 / seeds) ** 0.5 * 100.0
            rep.check(tag, "coverage at 2 sigma, %", 95.4, r["cov"], max(binom, 4.5))
            rep.check(tag, "mean error / s.e.", 0.0, r["se"], 3.0)
            rep.check(tag, "mean sigma / scatter", 1.0, r["ratio"], 0.25)
            table.append([r["case"], seeds, rays, "%.6e" % r["exact"], "%.1f" % r["cov"],
                          "%+.2e" % r["mean"], "%+.2f" % r["se"], "%.3f" % r["ratio"]])
    full = "--write" in sys.argv or "--full" in sys.argv or os.environ.get("RECOIL_VALIDATION_JSON")
    if full:
        ctab = []
        for mode in ("emission", "thermal"):
            runs = [recoil(exe, "solve", "--mode", mode, "--seed", s) for s in range(1, 13)]
            for d, axis in enumerate("xyz"):
                vals = [r["acceleration_m_s2"][d] for r in runs]
                sig = statistics.mean(r["acceleration_err_m_s2"][d] for r in runs)
                sc = statistics.stdev(vals)
                rep.check("Cassini %s (12 seeds)" % mode, "a_%s: mean sigma / scatter" % axis, 1.0,
                          sig / sc, 0.6 if sig / sc > 1 else 0.5)
                ctab.append([mode, axis, "%.5e" % statistics.mean(vals), "%.3e" % sc,
                             "%.3e" % sig, "%.2f" % (sig / sc)])
        rep.table("Cassini (built-in model, 0.2 m mesh, 1000 rays): acceleration over 12 seeds",
                  ["mode", "axis", "mean a, m/s^2", "scatter", "mean printed sigma",
                   "sigma / scatter"], ctab, key="coverage-cassini")
    rep.table("Coverage over seeds (printed sigma: ray noise propagated through the "
              "symmetrisation, the closure fitting and the radiosity, docs/theory.md Eqs. "
              "10k-10m, 18a-18c)",
              ["value", "seeds", "rays/face", "exact", "within 2 sigma, %", "mean error",
               "mean error / s.e.", "sigma / scatter"], table, key="coverage")
    return rep.write(__doc__.split("\n\n")[1])


if __name__ == "__main__":
    sys.exit(main())
