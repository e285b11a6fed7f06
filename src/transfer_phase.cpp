// The phase of H(jw) continuous from 0 Hz (docs/theory.md Eq. 2.10), whatever a sweep's start.
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "gyrochain/error.hpp"
#include "gyrochain/transfer.hpp"

namespace gyrochain {

namespace {

double wrap_deg(double deg) { return deg - 360.0 * std::round(deg / 360.0); }

// Sum of arg(jw - p) over the poles (deg): each term moves continuously with w for a pole off
// the jw axis, so the sum needs no unwrapping (Eq. 2.10).
double pole_angles_deg(const std::vector<std::complex<double>>& poles, double f_hz) {
  const std::complex<double> s(0.0, 2.0 * std::numbers::pi * f_hz);
  double sum = 0.0;
  for (const auto& p : poles) sum += std::arg(s - p);
  return sum * 180.0 / std::numbers::pi;
}

// The rest of the phase, arg(H/reference) + the pole angles: the numerator's (zeros' and gain's)
// angle, wrapped to (-180, 180].
double residual_deg(const Transfer& tf, const std::vector<std::complex<double>>& poles, double f_hz,
                    double reference) {
  return wrap_deg(std::arg(tf.response(f_hz) / reference) * 180.0 / std::numbers::pi +
                  pole_angles_deg(poles, f_hz));
}

// Eq. 2.10 for H/reference: reference 1 gives the phase of H, reference H(0) the lag from DC.
double continuous_phase_of(const Transfer& tf, double f_hz, double reference) {
  if (!(f_hz > 0.0) || !std::isfinite(f_hz))
    throw InputError("f_hz", "must be > 0 Hz and finite");
  const std::vector<std::complex<double>> poles = tf.poles();
  // Start three decades below the slowest pole (and below f_hz), where the numerator's angle is
  // its DC value, and unwrap that angle on a 20-per-decade log grid up to f_hz.
  double lo = f_hz;
  for (const auto& p : poles)
    if (std::abs(p) > 0.0) lo = std::min(lo, std::abs(p) / (2.0 * std::numbers::pi));
  lo *= 1e-3;
  const long steps = std::max(1L, static_cast<long>(std::ceil(20.0 * std::log10(f_hz / lo))));
  const double ratio = std::pow(f_hz / lo, 1.0 / static_cast<double>(steps));
  double prev = residual_deg(tf, poles, lo, reference);
  double f = lo;
  for (long i = 1; i <= steps; ++i) {
    f = i == steps ? f_hz : f * ratio;
    const double r = residual_deg(tf, poles, f, reference);
    prev = r - 360.0 * std::round((r - prev) / 360.0);
  }
  return prev - pole_angles_deg(poles, f_hz);
}

}  // namespace

double continuous_phase_deg(const Transfer& tf, double f_hz) { return continuous_phase_of(tf, f_hz, 1.0); }

double phase_from_dc_deg(const Transfer& tf, double f_hz) {
  const double h0 = tf.dc_gain();
  if (!(h0 != 0.0) || !std::isfinite(h0))
    throw InputError("f_hz", "the phase from DC needs a chain with a finite, non-zero DC gain");
  return continuous_phase_of(tf, f_hz, h0);
}

}  // namespace gyrochain
