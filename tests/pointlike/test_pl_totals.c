/*
 * test_pl_totals.c -- rc_pl_part_totals on a hand-made result: three
 * entries (two modelling part 0, one part 2) and one that models no part,
 * against the sums written out here (power-weighted fractions, force per
 * watt of the summed power, zeros for a part without sources).
 */
#include <math.h>
#include <string.h>

#include "rc_test.h"
#include "pointlike/rc_pointlike.h"

int main(void) {
  enum { NP = 3 };
  double ill[4][NP] = {{0.1, 0.2, 0.3}, {0.5, 0.0, 0.25}, {0.0, 0.4, 0.0}, {1, 1, 1}};
  rc_pl_entry en[4];
  memset(en, 0, sizeof en);
  size_t part[4] = {0, 0, 2, (size_t)-1};
  double power[4] = {2.0, 6.0, 5.0, 100.0};
  double force[4][3] = {{1e-9, 2e-9, 3e-9}, {-4e-9, 0, 1e-9}, {0, 0, 7e-9}, {1, 1, 1}};
  for (int k = 0; k < 4; k++) {
    en[k].part = part[k];
    en[k].power = power[k];
    en[k].illuminated = ill[k];
    memcpy(en[k].force, force[k], sizeof force[k]);
  }
  rc_pl_result r;
  memset(&r, 0, sizeof r);
  r.npart = NP;
  r.nentry = 4;
  r.entry = en;
  double P[NP], fpw[3 * NP], frac[NP * NP];
  rc_pl_part_totals(&r, P, fpw, frac);
  RC_CHECK(P[0] == 8.0 && P[1] == 0.0 && P[2] == 5.0, "powers %g %g %g", P[0], P[1], P[2]);
  double want0[3] = {(1e-9 - 4e-9) / 8, 2e-9 / 8, (3e-9 + 1e-9) / 8};
  for (int d = 0; d < 3; d++) {
    RC_CHECK_CLOSE(fpw[d], want0[d], 1e-15, 0, "part 0 force per watt");
    RC_CHECK(fpw[3 + d] == 0.0, "part 1 has no sources");
  }
  RC_CHECK_CLOSE(fpw[8], 7e-9 / 5, 1e-15, 0, "part 2 force per watt");
  RC_CHECK_CLOSE(frac[0 * NP + 0], (2 * 0.1 + 6 * 0.5) / 8, 1e-15, 0, "fraction 0 -> 0");
  RC_CHECK_CLOSE(frac[0 * NP + 1], (2 * 0.2) / 8, 1e-15, 0, "fraction 0 -> 1");
  RC_CHECK_CLOSE(frac[0 * NP + 2], (2 * 0.3 + 6 * 0.25) / 8, 1e-15, 0, "fraction 0 -> 2");
  RC_CHECK(frac[1 * NP + 0] == 0 && frac[1 * NP + 2] == 0, "no fractions without sources");
  RC_CHECK_CLOSE(frac[2 * NP + 1], 0.4, 1e-15, 0, "fraction 2 -> 1");
  return rc_test_summary("pointlike_totals");
}
