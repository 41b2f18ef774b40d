// Psychometric score (paper Section 4.1, eq. 7): a cumulative Gaussian of
// the raw TPDM value R,
//
//   score = Phi(a + b R),  a = -1.14, b = 11.47,
//
// Phi the standard normal CDF. The paper prints the upper-tail integral,
// which would decrease as distortion grows; the fitted MOS scale rises with
// distortion, so the lower tail is meant (docs/choices.md).
#pragma once

namespace tpdm {

inline constexpr double kPaperScoreA = -1.14;
inline constexpr double kPaperScoreB = 11.47;

// Standard normal cumulative distribution function.
double normal_cdf(double x);

double psychometric_score(double value, double a = kPaperScoreA, double b = kPaperScoreB);

}  // namespace tpdm
