// 95 % intervals for the rates in Table 2: a 10-round cell has 90-100 attempts, so its success
// rate carries +-5-10 points of sampling noise that a bare percentage hides.
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>

namespace vgrasp::bench {

// Wilson score interval of a binomial proportion k / n (Wilson 1927; Brown, Cai & DasGupta 2001
// recommend it over the normal approximation for n ~ 100 and rates near 0 or 1). z = 1.96: 95 %.
// n = 0 gives [0, 1].
inline std::pair<double, double> wilson_interval(int k, int n, double z = 1.959963984540054) {
  if (n <= 0) return {0.0, 1.0};
  const double p = static_cast<double>(k) / n, z2 = z * z;
  const double denom = 1.0 + z2 / n;
  const double centre = (p + z2 / (2.0 * n)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / denom;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

}  // namespace vgrasp::bench
