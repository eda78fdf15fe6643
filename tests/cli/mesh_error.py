#!/usr/bin/env python3
"""solve --mesh-error (docs/theory.md, section 11) against discretisation
errors known in closed form, never against recoil's own output:

- emission mode, the outside of an open cone (radius r at z = 0, apex at
  z = L) emitting W: nothing reflects or shadows, so the exact force is
  F_z = -(2/3)(W/c) r / sqrt(r^2 + L^2) (base area over lateral area, Eq. 9),
  and the inscribed facets' error (O(h^2)) is f_h - F_z.  Over four seeds the
  two-level estimate (formal order 2) must lie within 0.5x-2x of that true
  error and the extrapolated value must be closer to F_z than f_h; F_x and
  F_y have no mesh error (symmetry), so their level differences are ray
  noise: at least 6 of 8 must be reported unresolved (|f_2 - f_1| < 2
  sigma_12), and their rms in units of sigma_12 must be near 1;
  three finer levels (--mesh-ratio 0.5) must observe an order in [1.5, 2.5]
  with the same accuracy;
- three coarser levels of the default mesh hold the cone at its lowest 12
  segments: reported (held_primitives), and the order falls back to 2;
- thermal mode, an isolated sphere (radius r, power P, emissivity eps):
  eps sigma A (T^4 - T_sink^4) = P with the exact A = 4 pi r^2 gives the
  exact temperature; the estimated temperature error must lie within
  0.5x-2x of the true one, with two and with three levels;
- the text output prints the estimate beside the ray standard error.

usage: mesh_error.py RECOIL CONE_SCENE SPHERE_SCENE
"""
import json
import math
import subprocess
import sys

C = 299792458.0
SIGMA = 5.670374419e-8


def run(args):
    return subprocess.run(args, capture_output=True, text=True, timeout=300)


def main():
    recoil, cone, sphere = sys.argv[1], sys.argv[2], sys.argv[3]
    passed = failed = 0

    def check(cond, what):
        nonlocal passed, failed
        passed += bool(cond)
        failed += not cond
        print(("ok   " if cond else "FAIL ") + what)

    def solve(scene, *args):
        p = run([recoil, "solve", scene, "--mesh-error", "--json"] + [str(a) for a in args])
        check(p.returncode == 0, "solve %s %s: exit %d %s" % (scene, args, p.returncode,
                                                            p.stderr.strip()))
        return json.loads(p.stdout) if p.returncode == 0 else None

    def against(label, value, me, exact, kind):
        """me: the estimate's group entry (lists of one component)."""
        true = value - exact
        est, ext = me["error"], me["extrapolated"]
        check(me["kind"] == kind, "%s: kind %s (want %s), order %s" % (label, me["kind"], kind,
                                                                     me["order"]))
        if est is None:
            check(False, "%s: no estimate" % label)
            return
        q = est / true
        check(0.5 <= q <= 2.0, "%s: estimated error %.4e vs true %.4e (ratio %.3f, want 0.5-2)"
              % (label, est, true, q))
        check(abs(ext - exact) < abs(value - exact),
              "%s: extrapolated %.8e closer to %.8e than %.8e" % (label, ext, exact, value))

    def pick(group, d):
        return {k: (v[d] if isinstance(v, list) else v) for k, v in group.items()
                if k not in ("levels", "ray_sigma")}

    # cone: exact force
    r, L, W = 0.5, 1.0, 100.0
    Fz = -2.0 / 3.0 * W / C * r / math.hypot(r, L)
    unresolved, z = 0, []
    for seed in (1, 2, 3, 4):
        res = solve(cone, "--mode", "emission", "--seed", seed)
        if res:
            # x, y: no mesh error (symmetry), so f_2 - f_1 is ray noise of sigma_12
            g = res["mesh_error"]["force_N"]
            for d in (0, 1):
                unresolved += g["kind"][d] == "unresolved"
                s12 = math.hypot(g["ray_sigma"][0][d], g["ray_sigma"][1][d])
                z.append((g["levels"][1][d] - g["levels"][0][d]) / s12)
            me = res["mesh_error"]
            check(me["levels"] == 2 and me["mesh_scale"] == [1, 2], "cone: levels 1, 2")
            against("cone seed %d F_z" % seed, res["force_N"][2], pick(me["force_N"], 2), Fz,
                    "formal")
            against("cone seed %d a_z" % seed, res["acceleration_m_s2"][2],
                    pick(me["acceleration_m_s2"], 2), Fz / 2.0, "formal")
    # P(|N(0,1)| > 2) = 4.6 %: at most 2 of 8 resolved (P < 1 % if sigma_12 is right)
    check(unresolved >= 6, "cone F_x, F_y (no mesh error): %d of 8 unresolved (want >= 6)"
          % unresolved)
    rms = math.sqrt(sum(v * v for v in z) / len(z)) if z else float("nan")
    check(0.3 <= rms <= 2.0, "cone F_x, F_y: rms of (f_2 - f_1) / sigma_12 = %.2f (want ~1)" % rms)
    res = solve(cone, "--mode", "emission", "--max-edge", 0.2, "--mesh-levels", 3,
                "--mesh-ratio", 0.5)
    if res:
        me = pick(res["mesh_error"]["force_N"], 2)
        check(1.5 <= me["order"] <= 2.5, "cone finer levels: observed order %.3f in [1.5, 2.5]"
              % me["order"])
        against("cone finer levels F_z", res["force_N"][2], me, Fz, "observed")
    res = solve(cone, "--mode", "emission", "--mesh-levels", 3)
    if res:
        me = res["mesh_error"]
        check(me["held_primitives"] == [0, 0, 1], "cone coarser levels: held %s, want [0, 0, 1]"
              % me["held_primitives"])
        check(me["force_N"]["kind"][2] == "formal-fallback",
              "cone coarser levels: kind %s, want formal-fallback" % me["force_N"]["kind"][2])

    # sphere: exact temperature
    r, P, eps, Ts = 0.5, 100.0, 0.8, 2.7
    T = (P / (eps * SIGMA * 4.0 * math.pi * r * r) + Ts**4) ** 0.25
    for args, kind in (([], "formal"),
                       (["--max-edge", 0.2, "--mesh-levels", 3, "--mesh-ratio", 0.5], "observed")):
        res = solve(sphere, "--force-only", "--rays", 100, *args)
        if res:
            nlev = 3 if "--mesh-levels" in args else 2
            check(res["mesh_error"]["held_primitives"] == [0] * nlev,
                  "sphere %s: no primitive held (%s)" % (kind, res["mesh_error"]["held_primitives"]))
            me = res["mesh_error"]["temperature_K"]["sphere"]
            against("sphere %s T" % kind, res["parts"][0]["temperature_K"], pick(me, 0), T, kind)

    p = run([recoil, "solve", cone, "--mode", "emission", "--mesh-error"])
    line = [s for s in p.stdout.splitlines() if s.strip().startswith("force_z")]
    check(p.returncode == 0 and len(line) == 1 and "(ray) ±" in line[0] and "(mesh, p = 2.00"
          in line[0], "text: %s" % (line[0].strip() if line else p.stdout[-200:]))
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
