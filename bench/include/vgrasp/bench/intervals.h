// 95 % intervals for Table 2: a 10-round cell has 90-100 attempts, so its success rate carries
// +-5-10 points of sampling noise that a bare percentage hides — Wilson's interval for the rates;
// the means (completeness, calculation time) are resampled by round, the unit the experiment
// repeats (its objects and background are drawn per round, so a round's detections are not
// independent of each other).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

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

// Percentile bootstrap interval of the mean of all values, resampling the groups (rounds) with
// replacement `resamples` times (Efron & Tibshirani 1993, ch. 13): the mean of each resample pools
// the drawn groups' values; the interval is the 2.5th and 97.5th percentiles (nearest rank) of
// those means. Deterministic: a fixed generator (splitmix64) seeded with `seed`, so the same log
// gives the same table. Empty groups count as drawn but add no value; no values at all: {0, 0}.
inline std::pair<double, double> bootstrap_mean_interval(
    const std::vector<std::vector<double>>& groups, int resamples = 2000, uint64_t seed = 1) {
  const size_t g = groups.size();
  if (g == 0 || resamples <= 0) return {0.0, 0.0};
  uint64_t state = seed;
  auto next = [&state] {
    uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  };
  std::vector<double> sum(g, 0.0), count(g, 0.0);
  for (size_t i = 0; i < g; ++i) {
    for (double v : groups[i]) sum[i] += v;
    count[i] = static_cast<double>(groups[i].size());
  }
  std::vector<double> means;
  means.reserve(static_cast<size_t>(resamples));
  for (int b = 0; b < resamples; ++b) {
    double s = 0, n = 0;
    for (size_t k = 0; k < g; ++k) {
      const size_t i = static_cast<size_t>(next() % g);
      s += sum[i];
      n += count[i];
    }
    if (n > 0) means.push_back(s / n);
  }
  if (means.empty()) return {0.0, 0.0};
  std::sort(means.begin(), means.end());
  auto rank = [&](double q) {
    const double r = std::ceil(q * static_cast<double>(means.size()));
    return means[static_cast<size_t>(std::clamp(r, 1.0, static_cast<double>(means.size()))) - 1];
  };
  return {rank(0.025), rank(0.975)};
}

}  // namespace vgrasp::bench
