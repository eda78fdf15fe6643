/*
 * rc_paper.c -- the seed paper's coefficient formulas (rc_paper.h, (Eqs. P1–P7)).
 * Stateless: every function is a closed-form evaluation of its inputs.
 */
#include "rc_paper.h"

#include <math.h>

#include "../core/rc_vec.h"
#include "../force/rc_force.h"

static const char *const symbol_names[RC_PAPER_NSYMBOL] = {"kd1", "ks1",   "kd5",
                                                           "ks5", "W_top", "W_bottom"};

double rc_pl_paper_w_elec(double t_yr) {
  return RC_PAPER_W_ELEC0 * exp2(-t_yr / RC_PAPER_ELEC_HALF_LIFE_YR); /* (Eq. P1) */
}

double rc_pl_paper_w_total(double t_yr) {
  return RC_PAPER_W_TOTAL0 * exp2(-t_yr / RC_PAPER_PU_HALF_LIFE_YR); /* (Eq. P2) */
}

double rc_pl_paper_w_rtg(double t_yr) {
  return rc_pl_paper_w_total(t_yr) - rc_pl_paper_w_elec(t_yr); /* (Eq. P3) */
}

void rc_pl_paper_nominal(double *v) {
  v[RC_PAPER_KD1] = 0.6;
  v[RC_PAPER_KS1] = 0.1;
  v[RC_PAPER_KD5] = 0.3;
  v[RC_PAPER_KS5] = 0.1;
  v[RC_PAPER_W_TOP] = 47.2;
  v[RC_PAPER_W_BOTTOM] = 121.0;
}

rc_status rc_pl_paper_eval(const double *v, double *force, double *accel, rc_error *err) {
  rc_status status = RC_OK;
  for (int k = 0; k < RC_PAPER_NSYMBOL; k++) {
    int refl = k <= RC_PAPER_KS5;
    if (!isfinite(v[k]) || (refl && (v[k] < 0.0 || v[k] > 1.0)) || (!refl && v[k] < 0.0)) {
      RC_FAIL(RC_ERR_INPUT, NULL, 0, "paper:%s = %.17g: %s", symbol_names[k], v[k],
              refl ? "a reflectance must lie in [0, 1]" : "a power must be finite and >= 0");
    }
  }
  const double c = RC_SPEED_OF_LIGHT;
  double kd1 = v[RC_PAPER_KD1], ks1 = v[RC_PAPER_KS1];
  double kd5 = v[RC_PAPER_KD5], ks5 = v[RC_PAPER_KS5];
  double w1 = rc_pl_paper_w_rtg(RC_PAPER_EPOCH_YR) / 3.0; /* (Eq. P3) */
  /* (Eq. P4): one RTG on +x, then the three rotated copies */
  double fx = (-0.0356 - 0.0204 * kd1 - 0.0466 * ks1) * w1 / c;
  double fz = (0.240 + 0.159 * kd1 + 0.193 * ks1) * w1 / c;
  static const double angle_deg[3] = {0.0, 120.0, 180.0};
  rc_vec3 f = rc_v3(0, 0, 0);
  for (int r = 0; r < 3; r++) {
    rc_xform rz = rc_xform_rotation(rc_v3(0, 0, 1), angle_deg[r]);
    f = rc_v3_add(f, rc_xform_vector(&rz, rc_v3(fx, 0.0, fz)));
  }
  /* (Eq. P5) top wall onto the antenna back, (Eq. P6) bottom wall */
  f.z += (-2.0 / 3.0 + 0.492 + 0.387 * kd5 + 0.236 * ks5) * v[RC_PAPER_W_TOP] / c;
  f.z += 2.0 / 3.0 * v[RC_PAPER_W_BOTTOM] / c;
  if (force) {
    rc_v3_store(force, f);
  }
  if (accel) {
    rc_v3_store(accel, rc_v3_scale(f, 1.0 / RC_PAPER_MASS)); /* (Eq. P7) */
  }
cleanup:
  return status;
}
