/*
 * test_paper.c -- paper mode (src/pointlike/rc_paper.h): the seed paper's
 * coefficient formulas against the paper's own published numbers
 * (../shared/reference/cassini-thermal-acceleration-paper.tex).
 *
 *   1. Powers at t = 4.75 yr: the paper prints W_total = 12521 W,
 *      W_elec = 724 W, W_RTG = 11797 W, rounded to the watt: tolerance
 *      0.5 W (+ 1e-9 W of arithmetic).
 *   2. The formulas written out here independently (one RTG's F11 summed
 *      over the rotations by 0, 120 and 180 degrees with the cosines and
 *      sines written as 1, -1/2, -1 and 0, sqrt(3)/2, 0) must equal
 *      rc_pl_paper_eval to 1e-12 relative, for the table's scenarios and an
 *      arbitrary point.
 *   3. Against the paper's Table "baseline scenarios" (a in 1e-11 m/s^2):
 *      a_z within 3.5 %.  Why that wide: the table's a_z are 2.0 to 3.2 %
 *      BELOW the paper's own formulas at its own powers (scenario 2: 269
 *      printed, 276.8 from the formula), while the 3-digit rounding of its
 *      coefficients moves a_z by at most 0.2 %; the discrepancy is the
 *      paper's, and this test documents it rather than hides it (a test
 *      that the formula sits above the table, by 1.5 % at least, pins the
 *      sign).  a_y and |a_x| agree to 1.5 % (the table's are 0.6 to 1.1 %
 *      smaller in magnitude, again more than the 3-digit rounding of the
 *      printed values, e.g. -15.0 vs -15.15); the sign of a_x is
 *      opposite to the table's with the rotations the paper states (the
 *      sum of cos(0), cos(120), cos(180) is -1/2 and F11_x < 0), which this
 *      test also pins.
 *   4. Bad input: a reflectance outside [0, 1] or a negative power is
 *      RC_ERR_INPUT naming the symbol.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "pointlike/rc_paper.h"
#include "rc_test.h"

#define C_LIGHT 299792458.0

/* v: kd1 ks1 kd5 ks5 W_top W_bottom -> a (m/s^2) */
static void formula(const double *v, double *a) {
  double w_total = 13000.0 * pow(2.0, -4.75 / 87.7);
  double w_elec = 878.0 * pow(2.0, -4.75 / 17.1);
  double w1 = (w_total - w_elec) / 3.0;
  double fx = (-0.0356 - 0.0204 * v[0] - 0.0466 * v[1]) * w1 / C_LIGHT;
  double fz = (0.240 + 0.159 * v[0] + 0.193 * v[1]) * w1 / C_LIGHT;
  double m = 4591.0;
  a[0] = fx * (1.0 - 0.5 - 1.0) / m;
  a[1] = fx * (0.0 + sqrt(3.0) / 2.0 + 0.0) / m;
  a[2] = (3.0 * fz + (-2.0 / 3.0 + 0.492 + 0.387 * v[2] + 0.236 * v[3]) * v[4] / C_LIGHT +
          (2.0 / 3.0) * v[5] / C_LIGHT) /
         m;
}

int main(void) {
  /* 1. powers */
  RC_CHECK_CLOSE(rc_pl_paper_w_total(4.75), 12521.0, 0.0, 0.5 + 1e-9, "W_total(4.75 yr)");
  RC_CHECK_CLOSE(rc_pl_paper_w_elec(4.75), 724.0, 0.0, 0.5 + 1e-9, "W_elec(4.75 yr)");
  RC_CHECK_CLOSE(rc_pl_paper_w_rtg(4.75), 11797.0, 0.0, 0.5 + 1e-9, "W_RTG(4.75 yr)");
  RC_CHECK_CLOSE(rc_pl_paper_w_elec(0.0), 878.0, 1e-15, 0.0, "W_elec(0)");
  RC_CHECK_CLOSE(rc_pl_paper_w_total(87.7), 6500.0, 1e-14, 0.0, "W_total after one half-life");

  /* the table: W_bottom, W_top, k_d,umbr, k_s,umbr -> a_x, a_y, a_z (1e-11 m/s^2);
   * scenario 5 takes the antenna's k_d5 = k_s5 = 0 (the paper does not say) */
  static const double table[5][7] = {{0, 0, 0.0, 0.0, -5.09, -8.81, 200},
                                     {0, 0, 0.4, 0.1, -6.87, -11.9, 269},
                                     {0, 0, 0.8, 0.2, -8.65, -15.0, 337},
                                     {724, 0, 0.8, 0.2, -8.65, -15.0, 372},
                                     {47.2, 121, 0.4, 0.1, -6.87, -11.9, 272}};
  double worst = 0.0;
  for (int k = 0; k < 5; k++) {
    const double *row = table[k];
    double v[RC_PAPER_NSYMBOL] = {0};
    v[RC_PAPER_KD1] = row[2];
    v[RC_PAPER_KS1] = row[3];
    v[RC_PAPER_W_BOTTOM] = row[0];
    v[RC_PAPER_W_TOP] = row[1];
    double f[3], a[3], want[3];
    rc_error err;
    rc_error_clear(&err);
    rc_status st = rc_pl_paper_eval(v, f, a, &err);
    RC_CHECK(st == RC_OK, "scenario %d: %s", k + 1, err.message);
    /* 2. the formulas written out */
    double vv[6] = {v[0], v[1], v[2], v[3], v[4], v[5]};
    formula(vv, want);
    for (int d = 0; d < 3; d++) {
      RC_CHECK_CLOSE(a[d], want[d], 1e-12, 0.0, "acceleration vs the formula");
      RC_CHECK_CLOSE(f[d], want[d] * 4591.0, 1e-12, 0.0, "force = m a");
    }
    /* 3. the table */
    double az = a[2] / 1e-11, ay = a[1] / 1e-11, ax = a[0] / 1e-11;
    double rel = az / row[6] - 1.0;
    worst = fmax(worst, fabs(rel));
    printf(
        "scenario %d: a = (%.2f, %.2f, %.1f) e-11 m/s^2, paper (%.2f, %.2f, %.0f): a_z %+.1f %%\n",
        k + 1, ax, ay, az, row[4], row[5], row[6], 100 * rel);
    RC_CHECK(fabs(rel) <= 0.035, "scenario %d: a_z %.1f vs the paper's %.0f (%.1f %%, tol 3.5 %%)",
             k + 1, az, row[6], 100 * rel);
    RC_CHECK(rel >= 0.015, "scenario %d: the formula sits above the table (%.1f %%)", k + 1,
             100 * rel);
    RC_CHECK_CLOSE(ay, row[5], 0.015, 0.0, "a_y vs the table (1.5 %)");
    RC_CHECK_CLOSE(fabs(ax), fabs(row[4]), 0.015, 0.0, "|a_x| vs the table (1.5 %)");
    RC_CHECK(ax > 0 && row[4] < 0, "scenario %d: a_x sign opposite to the table's", k + 1);
  }
  printf("largest a_z difference to the paper's table: %.1f %%\n", 100 * worst);
  /* an arbitrary point, and the nominal values */
  {
    double v[6] = {0.71, 0.13, 0.52, 0.07, 80.5, 33.0}, a[3], want[3];
    rc_error err;
    rc_error_clear(&err);
    RC_CHECK(rc_pl_paper_eval(v, NULL, a, &err) == RC_OK, "arbitrary point: %s", err.message);
    formula(v, want);
    for (int d = 0; d < 3; d++) {
      RC_CHECK_CLOSE(a[d], want[d], 1e-12, 0.0, "arbitrary point vs the formula");
    }
    double nom[RC_PAPER_NSYMBOL];
    rc_pl_paper_nominal(nom);
    RC_CHECK(nom[RC_PAPER_KD1] == 0.6 && nom[RC_PAPER_KS1] == 0.1 && nom[RC_PAPER_KD5] == 0.3 &&
                 nom[RC_PAPER_KS5] == 0.1 && nom[RC_PAPER_W_TOP] == 47.2 &&
                 nom[RC_PAPER_W_BOTTOM] == 121.0,
             "nominal values are the Monte Carlo table's means");
  }
  /* 4. bad input */
  {
    double v[6] = {0.6, 0.1, 1.5, 0.1, 47.2, 121.0}, a[3] = {-1, -1, -1};
    rc_error err;
    rc_error_clear(&err);
    rc_status st = rc_pl_paper_eval(v, NULL, a, &err);
    RC_CHECK(st == RC_ERR_INPUT && strstr(err.message, "kd5") != NULL && a[0] == -1,
             "kd5 = 1.5 refused (%s)", err.message);
    v[2] = 0.3;
    v[5] = -1.0;
    rc_error_clear(&err);
    st = rc_pl_paper_eval(v, NULL, a, &err);
    RC_CHECK(st == RC_ERR_INPUT && strstr(err.message, "W_bottom") != NULL,
             "W_bottom = -1 refused (%s)", err.message);
    v[5] = NAN;
    rc_error_clear(&err);
    RC_CHECK(rc_pl_paper_eval(v, NULL, a, &err) == RC_ERR_INPUT, "NaN refused");
  }
  return rc_test_summary("paper");
}
