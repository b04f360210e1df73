#pragma once

#include <cstddef>
#include <optional>
#include <span>

namespace formation::study {

/// A confidence interval for a proportion, within [0, 1].
struct Interval {
  double low = 0.0;
  double high = 1.0;
};

/// The normal quantile of a two-sided 95 % interval, Phi^-1(0.975).
inline constexpr double kZ95 = 1.959963984540054;

/// The Wilson score interval of `successes` out of `trials` at normal
/// quantile z (95 % by default): unlike the normal ("Wald") interval it
/// stays inside [0, 1] and does not collapse to a point at 0/n or n/n,
/// which small sweeps hit all the time. nullopt for 0 trials.
/// Precondition: successes <= trials.
std::optional<Interval> wilson_interval(std::size_t successes, std::size_t trials, double z = kZ95);

/// The p-quantile (p in [0, 1]) of values, by linear interpolation between
/// order statistics: Hyndman and Fan's definition 7, the default of R's
/// quantile() and of numpy.percentile. With n sorted values x[0..n-1], h =
/// (n - 1) p and the result x[floor h] + (h - floor h) (x[floor h + 1] -
/// x[floor h]). nullopt for no values. `values` need not be sorted.
std::optional<double> quantile(std::span<const double> values, double p);

/// The first quartile, median and third quartile (definition 7, as quantile()).
struct Quartiles {
  double q1 = 0.0;
  double median = 0.0;
  double q3 = 0.0;
};
/// nullopt for no values.
std::optional<Quartiles> quartiles(std::span<const double> values);

}  // namespace formation::study
