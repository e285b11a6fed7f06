// The bias correlation time: a first-order Gauss-Markov model fitted to the bias-instability
// region of an Allan deviation curve (docs/theory.md Eq. 6.20), with its interval.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "gyrochain/allan.hpp"

namespace gyrochain {

/// The one method of T_c's interval (allan --json's "interval_method", the formats' T_c line):
/// the jackknife of Eq. 6.20a, widened to hold the chi-squared profile's. Where the jackknife is
/// not finite, T_c is not identified (BiasCorrelation::reason says why): the profile alone is no
/// interval (docs/theory.md Eq. 6.20a, "One method").
inline constexpr const char* tc_interval_method =
    "jackknife: ln T_c over 8 stretches of the record, widened to hold the chi-squared profile's (Eq. 6.20a)";

/// A first-order Gauss-Markov bias b' = -b/T_c + w fitted to an Allan curve (Eq. 6.20).
struct BiasCorrelation {
  std::optional<double> correlation_time_s;  ///< T_c (s); empty when not identified
  std::optional<double> low_s;               ///< lower limit of T_c at AllanResult::ci_level (s)
  std::optional<double> high_s;              ///< upper limit (s)
  std::optional<double> sigma;               ///< the bias's rms sigma_b (units of the data, e.g. deg/s)
  /// The driving noise's density q_c = sigma_b sqrt(2/T_c) (units/sqrt(s)), the "bias random
  /// walk" of tools that model the bias as Gauss-Markov (Gazebo's bias_stddev is sigma_b).
  std::optional<double> driving_density;
  double significance = 0.0;  ///< sqrt of the chi-squared the Gauss-Markov term removes (Eq. 6.20)
  std::size_t points = 0;     ///< the fitted points used
  std::string reason;         ///< why T_c is not identified (empty when it is)
};

/// Fit sigma^2(tau) = N^2/tau + sigma_GM^2(tau; sigma_b, T_c) + K^2 tau/3 (Eq. 6.20, the
/// Gauss-Markov term of Eq. 4.8) to the fitted points of `allan` (AllanPoint::fitted), weighted by
/// their edf, scanning T_c over tau_min/10 to 10 tau_max; the interval at allan.ci_level is the
/// wider of the chi-squared profile's (within the chi-squared(1) quantile of its minimum) and the
/// delete-a-group jackknife's on ln T_c (Eq. 6.20a, AllanPoint::avar_without_group;
/// tc_interval_method). Not identified (reason given) with fewer than 5 points, when the term
/// removes less than allan.significance^2 of chi-squared, when the jackknife is not finite (fewer
/// than 5 fitted points with replicates, a replicate of zero variance or one no Gauss-Markov term
/// fits), or when the best T_c or its interval (either one) reaches the scan's edge.
BiasCorrelation fit_bias_correlation(const AllanResult& allan);

}  // namespace gyrochain
