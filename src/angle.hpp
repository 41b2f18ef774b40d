// atan2 from operations that vectorise, for the angles of eq. 1 (dihedral
// angles, millions per mesh) and eq. 3 (angles between directions).
//
// With n = min(|x|, |y|), d = max(|x|, |y|): atan(n/d) in [0, pi/4], as
// atan(s) with s = n/d, or pi/4 + atan(s) with s = (n - d)/(n + d) where
// n/d > tan(pi/8), so that |s| <= tan(pi/8). Then
//   atan(s) = s + s z P(z),  z = s^2,
// P of degree 10, the Chebyshev fit of (atan(s)/s - 1)/z on
// [0, (1.0001 tan(pi/8))^2] (error 3e-17; coefficients made with mpmath's
// chebyfit). The octant and the quadrant come back by pi/2 - a and pi - a
// (constants split in two doubles) and y's sign.
//
// Selections only, no branch and no FMA: a loop over it vectorises, and
// gives the same bits in every vector width (the library is compiled with
// -ffp-contract=off). Within 2 ulp of the correctly rounded atan2 (tested);
// the signed zeros as IEEE atan2 has them; NaN in, NaN out; meant for finite
// arguments (infinite ones give NaN).
#pragma once

#include <cmath>

namespace tpdm {

// atan2(ay, x) for ay = |y| >= 0 (not NaN), in [0, pi]: polynomial_atan2's
// value before y's sign, for callers whose y is never negative.
inline double polynomial_atan2_upper(double ay, double x) {
  constexpr double kTanPi8 = 0.41421356237309503;  // tan(pi/8)
  constexpr double kPi4Hi = 0.7853981633974483, kPi4Lo = 3.061616997868383e-17;
  constexpr double kPi2Hi = 1.5707963267948966, kPi2Lo = 6.123233995736766e-17;
  constexpr double kPiHi = 3.141592653589793, kPiLo = 1.2246467991473532e-16;
  constexpr double c0 = -0.3333333333333333, c1 = 0.19999999999995513, c2 = -0.1428571428466482,
                   c3 = 0.11111111015117626, c4 = -0.09090904572487347, c5 = 0.07692183059894114,
                   c6 = -0.06664509603255386, c7 = 0.05858132894427922, c8 = -0.05085365922344248,
                   c9 = 0.03922923713835943, c10 = -0.01917392228554793;
  const double ax = std::abs(x);
  const bool swap = ay > ax;
  const double n = swap ? ax : ay, d = swap ? ay : ax;  // n <= d
  const bool big = n > kTanPi8 * d;
  const double num = big ? n - d : n, den = big ? n + d : d;
  const double q = num / (den > 0 ? den : 1.0);  // a division in every lane (no trap to guard)
  const double s = den > 0 ? q : 0.0;
  const double z = s * s, z2 = z * z, z4 = z2 * z2;
  // P(z) in Estrin's form (short dependency chains).
  const double p = ((c0 + c1 * z) + z2 * (c2 + c3 * z)) + z4 * ((c4 + c5 * z) + z2 * (c6 + c7 * z)) +
                   (z4 * z4) * ((c8 + c9 * z) + z2 * c10);
  const double a = s + s * z * p;                            // atan(s)
  const double b = big ? kPi4Hi + (a + kPi4Lo) : a;          // atan(n/d), in [0, pi/4]
  const double c = swap ? (kPi2Hi - b) + kPi2Lo : b;         // atan(|y|/|x|), in [0, pi/2]
  return std::copysign(1.0, x) < 0 ? (kPiHi - c) + kPiLo : c;  // in [0, pi] (x = -0 too)
}

inline double polynomial_atan2(double y, double x) {
  const double r = std::copysign(polynomial_atan2_upper(std::abs(y), x), y);
  return x == x && y == y ? r : x + y;
}

}  // namespace tpdm
