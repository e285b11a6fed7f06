// Step-response analysis of a design: metrics of the simulated and of the analytic step
// (docs/theory.md Eqs. 4.13 and 4.14).
#pragma once

#include <string>
#include <vector>

#include "gyrochain/design.hpp"

namespace gyrochain {

/// The settling band: a response has settled once |s - 1| stays within this fraction (2 %).
inline constexpr double step_settling_band = 0.02;

/// Step-response figures of a normalized response s = (y - y0)/(y_final - y0).
struct StepMetrics {
  double rise_time_s = 0.0;        ///< 10 % to 90 % (s)
  double settling_time_s = 0.0;    ///< last time |s - 1| exceeds 2 % (s)
  double overshoot_percent = 0.0;  ///< max(s) - 1, in %, 0 when below 1
  double delay_s = 0.0;            ///< first time s reaches 50 % (s)
};

/// Metrics of a sampled response (times t_s (s), values y) rising from y0 towards y_final, with
/// crossings interpolated linearly between samples (Eq. 4.14's definitions).
/// @throws NumericalError when y_final == y0 or the response never reaches 90 %.
StepMetrics step_metrics(const std::vector<double>& t_s, const std::vector<double>& y, double y0, double y_final);

/// How the analytic step response is computed (StepComparison::analytic_method).
enum class StepMethod {
  closed_form,  ///< the two-pole chain's closed form (Eq. 4.13)
  state_space,  ///< the state space's step (Eq. 4.14)
};

/// The name the text and --json outputs give a method: "closed_form" or "state_space".
inline std::string to_string(StepMethod m) { return m == StepMethod::closed_form ? "closed_form" : "state_space"; }

/// Step response of a design, simulated and from the transfer function.
struct StepComparison {
  double rate_dps = 0.0;        ///< the step (deg/s)
  double sample_rate_hz = 0.0;  ///< fs of the simulation (Hz)
  double duration_s = 0.0;      ///< simulated time (s)
  double initial_v = 0.0;       ///< output before the step (V)
  double final_v = 0.0;         ///< DC output after it (V)
  StepMetrics simulated;        ///< from the exact simulation of the sampled step (ramp over [0, 1/fs])
  StepMetrics analytic;         ///< from the ideal step response of the transfer function
  std::vector<double> time_s;   ///< the simulation's sample times k/fs (s)
  std::vector<double> output_v; ///< its output at each sample (V); the input is 0 at sample 0, rate_dps after
  StepMethod analytic_method = StepMethod::state_space;  ///< how `analytic` is computed
  /// A sample longer than a tenth of the analytic rise time (Eq. 4.15): the simulated figures
  /// then show the first sample's ramp and the sampling more than the chain; names the rate that
  /// resolves it. Empty otherwise.
  std::vector<std::string> warnings;
};

class Chain;

/// Step response of the chain's output for a rate step 0 -> rate_dps (deg/s) at t = 0, simulated
/// at sample_rate_hz (Hz; 0 picks 1e5 Hz) for duration_s (s; 0 picks 25 time constants of the
/// slowest pole, at least 100 samples): ceil(duration_s·fs) + 1 samples.
/// @throws InputError "rate_dps: ..." for a step of 0 or beyond +/-1e5 deg/s, "sample_rate_hz: ..."
///         for a rate out of (0, 1e9] Hz or more than 2e7 samples, "duration_s: ..." for a negative
///         or non-finite duration, and one naming the design file
///         for an output with no DC response.
/// @throws NumericalError when the circuit has no DC steady state or the response does not settle.
/// From the chain's state space, and the closed form of Eq. 4.13 where the chain has one.
StepComparison step_response(const Chain& chain, double rate_dps, double sample_rate_hz = 0.0,
                             double duration_s = 0.0);

/// The step's figures alone: step_response's result without its samples (time_s and output_v
/// empty), for a caller that shows the step sampled at another rate and span (step_trace): the
/// report derives the step once this way.
/// @throws as step_response.
StepComparison step_figures(const Chain& chain, double rate_dps, double sample_rate_hz = 0.0,
                            double duration_s = 0.0);

/// A simulated step, sampled.
struct StepTrace {
  double sample_rate_hz = 0.0;  ///< fs (Hz)
  double duration_s = 0.0;      ///< (samples - 1)/fs (s)
  std::vector<double> time_s;   ///< the sample times k/fs (s)
  std::vector<double> output_v; ///< the output at each sample (V); the input is 0 at sample 0, the rate after
};

/// The simulation of the step `figures` describes (its rate_dps, from step_figures or
/// step_response) at sample_rate_hz (Hz) for duration_s (s): ceil(duration_s·fs) + 1 samples, the
/// samples step_response(chain, figures.rate_dps, sample_rate_hz, duration_s) keeps, without
/// deriving the figures again.
/// @throws InputError "sample_rate_hz: ..." for a rate out of (0, 1e9] Hz or more than 2e7
///         samples, "duration_s: ..." for a duration not > 0 or not finite.
StepTrace step_trace(const Chain& chain, const StepComparison& figures, double sample_rate_hz, double duration_s);

/// The ideal step response of a design's output, sampled for plotting.
struct StepCurve {
  std::vector<double> time_s;    ///< evenly spaced over [0, duration] (s)
  std::vector<double> output_v;  ///< the output at each instant, the instant after the step at t = 0 (V)
};

/// The ideal step 0 -> rate_dps (deg/s) at t = 0 at `points` instants over [0, duration_s] (s), by
/// the exact discretization of Eq. 4.14: x_k = x_f + Phi^k (x_0 - x_f) with Phi = e^{A dt},
/// dt = duration_s/(points - 1), y_k = C x_k + D [1, rate_dps]. One matrix exponential and a
/// matrix-vector product per point: cheap enough to redraw on every keystroke.
/// @throws InputError "rate_dps: ..." as step_response, "duration_s: ..." for a duration not > 0 or
///         not finite, "points: ..." for fewer than 2 or more than 1e6 points.
/// @throws NumericalError when the circuit has no DC steady state.
StepCurve step_curve(const Chain& chain, double rate_dps, double duration_s, std::size_t points);

}  // namespace gyrochain
