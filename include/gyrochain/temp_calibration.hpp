// Null and sensitivity against temperature: one least-squares fit of V = null(T) + S(T)·omega over
// readings that each carry their mean temperature (docs/theory.md Eqs. 5.16-5.18).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "gyrochain/readings.hpp"

namespace gyrochain {

/// Order of the temperature polynomials of null and sensitivity.
enum class TempModel { linear, quadratic };

/// "linear" or "quadratic".
const char* to_string(TempModel model);
/// The model named "linear" or "quadratic". @throws InputError ("temp_model") for another name.
TempModel parse_temp_model(const std::string& name);

/// One fitted coefficient with its standard error and 95 % interval (Student t, n - p dof).
struct TempCoefficient {
  double value = 0.0;
  double stderr_value = 0.0;
  std::array<double, 2> ci95{};
};

/// The fit of Eq. 5.16: null(T) = a0 + a1·dT (+ a2·dT²) (V, absolute), S(T) = s0 + s1·dT (+ s2·dT²)
/// (V per deg/s), dT = T - reference_c. Coefficient k has the unit of its term per K^k.
struct TempCalibration {
  TempModel model = TempModel::linear;
  double reference_c = 25.0;                ///< dT is measured from this (deg C)
  std::size_t readings = 0;                 ///< readings fitted (clipped ones left out)
  std::size_t dof = 0;                      ///< readings - coefficients
  double temperature_min_c = 0.0, temperature_max_c = 0.0;  ///< span of the readings' temperatures
  std::vector<TempCoefficient> null_v;                  ///< a0 (V), a1 (V/K), a2 (V/K²)
  std::vector<TempCoefficient> sensitivity_v_per_dps;   ///< s0 (V/(deg/s)), s1 (/K), s2 (/K²)
  /// RMS of V minus the fit without temperature terms (V = a0 + s0·omega, Eq. 5.18), and in deg/s.
  double residual_rms_before_v = 0.0, residual_rms_before_dps = 0.0;
  /// RMS of V minus the compensated model (Eq. 5.16), and of its rate error (Eq. 5.18), deg/s.
  double residual_rms_after_v = 0.0, residual_rms_after_dps = 0.0;

  /// null(T) (V, absolute), Eq. 5.16.
  double null_at(double temp_c) const;
  /// S(T) (V per deg/s), Eq. 5.16.
  double sensitivity_at(double temp_c) const;
  /// The compensated rate (V - null(T))/S(T) (deg/s), Eq. 5.18.
  double rate_dps(double output_v, double temp_c) const;
};

/// Fit null and sensitivity against temperature over every unclipped reading (Eq. 5.16) with
/// intervals from the covariance (Eq. 5.17) and the residuals before and after compensation.
/// @throws InputError naming readings.origin and the line of a reading without a temperature,
///         when there are no more readings than coefficients, or when the rates or temperatures
///         do not vary enough to separate the terms (a rank-deficient fit).
TempCalibration fit_temperature(const Readings& readings, TempModel model);

}  // namespace gyrochain
