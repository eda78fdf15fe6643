/*
 * rc_const.h -- the physical and mathematical constants of recoil, in SI,
 * each defined once (docs/theory.md cites them by these names).
 *
 *   RC_PI                 pi
 *   RC_SPEED_OF_LIGHT     c = 299 792 458 m/s (exact, SI 2019)
 *   RC_STEFAN_BOLTZMANN   sigma = 5.670374419e-8 W/(m^2 K^4) (CODATA 2018,
 *                         exact in SI 2019 to the digits given)
 */
#ifndef RC_CONST_H
#define RC_CONST_H

#define RC_PI 3.14159265358979323846
#define RC_SPEED_OF_LIGHT 299792458.0
#define RC_STEFAN_BOLTZMANN 5.670374419e-8

#endif /* RC_CONST_H */
