/*
 * rc_paper.h -- "paper mode": the seed paper's published coefficient
 * formulas for the Cassini thermal recoil force, evaluated directly (no
 * geometry, no rays; ../shared/reference/cassini-thermal-acceleration-paper.tex,
 * sections III.D-III.E and IV).
 *
 * Inputs are the six paper symbols of rc_target.h (RC_PAPER_KD1 ...
 * RC_PAPER_W_BOTTOM), a plain array of RC_PAPER_NSYMBOL doubles:
 * reflectances of the RTG cover interior (kd1, ks1) and of the antenna back
 * (kd5, ks5), and the powers of the main bus top wall (W_top) and of the
 * lower module's bottom wall (W_bottom), W.  With t the epoch in years
 * (RC_PAPER_EPOCH_YR = 4.75, June 2002) and c the speed of light:
 *
 *   (Eq. P1) W_elec(t)  = 878 * 2^(-t / 17.1) W                   (Eq. ElecPower)
 *   (Eq. P2) W_total(t) = 13000 * 2^(-t / 87.7) W                 (section III.E)
 *   (Eq. P3) W_RTG = W_total - W_elec, shared equally by the 3 RTGs: W_1 = W_RTG / 3
 *                                                              (Eq. RTGPower)
 *   (Eq. P4) F11 = (W_1 / c) [(-0.0356 - 0.0204 kd1 - 0.0466 ks1) e_x
 *                         + (0.240 + 0.159 kd1 + 0.193 ks1) e_z]
 *        for the RTG on the +x axis; the three RTGs contribute R_z(0) F11 +
 *        R_z(120 deg) F11 + R_z(180 deg) F11 (R_z a rotation about z, as the
 *        paper states it)
 *   (Eq. P5) F45 = (W_top / c)(-2/3 + 0.492 + 0.387 kd5 + 0.236 ks5) e_z
 *   (Eq. P6) F2  = (2/3)(W_bottom / c) e_z
 *   (Eq. P7) F = sum of (Eqs. P4–P6),  a = F / m,  m = RC_PAPER_MASS = 4591 kg.
 *
 * Known discrepancies with the paper's own table (reported, not hidden):
 * its a_z values are 2.0-3.2 % below (Eq. P7) at its own powers (scenario 2:
 * 269e-11 m/s^2 against 276.8e-11), more than the 3-digit rounding of its
 * coefficients explains (<= 0.2 %); and (Eq. P4) as stated gives a_x > 0 where
 * the table has a_x < 0 (|a_x| and a_y agree to the rounding).
 */
#ifndef RC_PAPER_H
#define RC_PAPER_H

#include "../core/rc_error.h"
#include "../scene/rc_target.h"

#define RC_PAPER_MASS 4591.0            /* kg, m_Cassini of the paper (DiBenedetto 2011) */
#define RC_PAPER_EPOCH_YR 4.75          /* years after launch (June 2002) */
#define RC_PAPER_W_ELEC0 878.0          /* W, electrical power at launch (Eq. P1) */
#define RC_PAPER_ELEC_HALF_LIFE_YR 17.1 /* years, combined half-life of (Eq. P1) */
#define RC_PAPER_W_TOTAL0 13000.0       /* W, total RTG thermal power at launch (Eq. P2) */
#define RC_PAPER_PU_HALF_LIFE_YR 87.7   /* years, Pu-238 (Eq. P2) */

/* (Eq. P1), (Eq. P2), (Eq. P3): powers at t_yr years after launch, W. */
double rc_pl_paper_w_elec(double t_yr);
double rc_pl_paper_w_total(double t_yr);
double rc_pl_paper_w_rtg(double t_yr);

/*
 * The nominal values of the six symbols (the means of the paper's Monte
 * Carlo table: kd1 0.6, ks1 0.1, kd5 0.3, ks5 0.1, W_top 47.2 W,
 * W_bottom 121 W), for symbols a study does not vary.  v: RC_PAPER_NSYMBOL.
 */
void rc_pl_paper_nominal(double *v);

/*
 * (Eq. P7) at the epoch RC_PAPER_EPOCH_YR: force (N) and acceleration (m/s^2)
 * in the spacecraft frame from v (RC_PAPER_NSYMBOL values, indexed by
 * RC_PAPER_*).  force or accel may be NULL.
 * Failure: RC_ERR_INPUT naming the symbol and its value when a reflectance
 * is outside [0, 1], a power is negative or any value is not finite
 * (outputs untouched).
 */
RC_NODISCARD rc_status rc_pl_paper_eval(const double *v, double *force, double *accel,
                                        rc_error *err);

#endif /* RC_PAPER_H */
