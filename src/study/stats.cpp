#include "study/stats.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace formation::study {

std::optional<Interval> wilson_interval(std::size_t successes, std::size_t trials, double z) {
  if (trials == 0) return std::nullopt;
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double denominator = 1.0 + z2 / n;
  const double centre = (p + z2 / (2.0 * n)) / denominator;
  const double half = z / denominator * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  // At 0/n and n/n one end is exactly 0 or 1 in exact arithmetic; rounding
  // must not push it a hair outside, or past the observed proportion.
  return Interval{successes == 0 ? 0.0 : std::clamp(centre - half, 0.0, p),
                  successes == trials ? 1.0 : std::clamp(centre + half, p, 1.0)};
}

namespace {
// Definition 7 on sorted values.
double sorted_quantile(const std::vector<double>& x, double p) {
  const double h = static_cast<double>(x.size() - 1) * std::clamp(p, 0.0, 1.0);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= x.size()) return x.back();
  return x[lo] + (h - static_cast<double>(lo)) * (x[lo + 1] - x[lo]);
}
}  // namespace

std::optional<double> quantile(std::span<const double> values, double p) {
  if (values.empty()) return std::nullopt;
  std::vector<double> x(values.begin(), values.end());
  std::sort(x.begin(), x.end());
  return sorted_quantile(x, p);
}

std::optional<Quartiles> quartiles(std::span<const double> values) {
  if (values.empty()) return std::nullopt;
  std::vector<double> x(values.begin(), values.end());
  std::sort(x.begin(), x.end());
  return Quartiles{sorted_quantile(x, 0.25), sorted_quantile(x, 0.5), sorted_quantile(x, 0.75)};
}

}  // namespace formation::study
