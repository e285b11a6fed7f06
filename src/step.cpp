// Step-response analysis: metrics of a sampled response, and the simulated and analytic steps of a
// design (Eqs. 4.13 and 4.14).
#include "gyrochain/step.hpp"

#include "gyrochain/chain.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>

#include <Eigen/Dense>
#include <fmt/core.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "gyrochain/error.hpp"
#include "numfmt.hpp"
#include "gyrochain/statespace.hpp"
#include "gyrochain/transfer.hpp"
#include "gyrochain/units.hpp"
#include "simulate_exact.hpp"

namespace gyrochain {

namespace {

// Eq. 4.15: the sampled step resolves the chain when a sample is at most this fraction of the
// analytic 10-90 % rise time.
constexpr double step_resolution = 0.1;

// Linear interpolation of the time where y crosses `level` between samples i-1 and i.
double interp_time(const std::vector<double>& t, const std::vector<double>& s, std::size_t i, double level) {
  if (i == 0) return t[0];
  const double ds = s[i] - s[i - 1];
  if (ds == 0.0) return t[i];
  return t[i - 1] + (level - s[i - 1]) / ds * (t[i] - t[i - 1]);
}

// Bisection for f(t) = level on [lo, hi], with f(lo) and f(hi) on either side.
double bisect(const std::function<double(double)>& f, double lo, double hi, double level) {
  const bool rising = f(hi) > f(lo);
  for (int it = 0; it < 200 && hi - lo > 1e-15 * std::max(1.0, hi); ++it) {
    const double mid = 0.5 * (lo + hi);
    if ((f(mid) < level) == rising)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

// Metrics of a normalized response known on a grid and as a function (for refinement).
StepMetrics metrics_refined(const std::vector<double>& t, const std::vector<double>& s,
                            const std::function<double(double)>& f) {
  StepMetrics m;
  auto first_at = [&](double level) {
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s[i] >= level) return i == 0 ? t[0] : bisect(f, t[i - 1], t[i], level);
    throw NumericalError("the step response never reaches " + format_shortest(level * 100) + " %");
  };
  m.delay_s = first_at(0.5);
  m.rise_time_s = first_at(0.9) - first_at(0.1);
  std::size_t imax = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s[i] > s[imax]) imax = i;
  double peak = s[imax];
  if (imax > 0 && imax + 1 < s.size()) {
    // Golden-section refinement of the peak.
    double a = t[imax - 1], b = t[imax + 1];
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int it = 0; it < 100; ++it) {
      const double c1 = b - g * (b - a), c2 = a + g * (b - a);
      if (f(c1) > f(c2)) b = c2; else a = c1;
    }
    peak = std::max(peak, f(0.5 * (a + b)));
  }
  m.overshoot_percent = std::max(0.0, (peak - 1.0) * 100.0);
  m.settling_time_s = 0.0;
  for (std::size_t i = s.size(); i-- > 0;) {
    if (std::abs(s[i] - 1.0) > step_settling_band) {
      if (i + 1 >= s.size()) throw NumericalError("the step response has not settled to 2 % by the end of the run");
      const double level = s[i] > 1.0 ? 1.0 + step_settling_band : 1.0 - step_settling_band;
      m.settling_time_s = bisect(f, t[i], t[i + 1], level);
      break;
    }
  }
  return m;
}

}  // namespace

StepMetrics step_metrics(const std::vector<double>& t, const std::vector<double>& y, double y0, double yf) {
  if (!(std::abs(yf - y0) > 0.0)) throw NumericalError("step metrics need a final value different from the initial one");
  std::vector<double> s(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) s[i] = (y[i] - y0) / (yf - y0);
  StepMetrics m;
  auto first_at = [&](double level) {
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s[i] >= level) return interp_time(t, s, i, level);
    throw NumericalError("the step response never reaches " + format_shortest(level * 100) + " %");
  };
  m.delay_s = first_at(0.5);
  m.rise_time_s = first_at(0.9) - first_at(0.1);
  const double peak = *std::max_element(s.begin(), s.end());
  m.overshoot_percent = std::max(0.0, (peak - 1.0) * 100.0);
  for (std::size_t i = s.size(); i-- > 0;) {
    if (std::abs(s[i] - 1.0) > step_settling_band) {
      if (i + 1 >= s.size()) throw NumericalError("the step response has not settled to 2 % by the end of the run");
      const double level = s[i] > 1.0 ? 1.0 + step_settling_band : 1.0 - step_settling_band;
      // Crossing of the band edge between samples i and i+1.
      const double ds = s[i + 1] - s[i];
      m.settling_time_s = ds == 0.0 ? t[i + 1] : t[i] + (level - s[i]) / ds * (t[i + 1] - t[i]);
      break;
    }
  }
  return m;
}


namespace {

void check_step_rate(double rate_dps) {
  if (!(rate_dps != 0.0) || !std::isfinite(rate_dps) || std::abs(rate_dps) > 1e5)
    throw InputError("rate_dps", "the step must be non-zero and within +/-1e5 deg/s, got " + format_shortest(rate_dps));
}

void check_step_fs(double fs) {
  if (!(fs > 0.0) || fs > 1e9) throw InputError("sample_rate_hz", "must be in (0, 1e9] Hz, got " + format_shortest(fs));
}

// The samples k/fs, k = 0 .. ceil(duration_s·fs), of a run of duration_s (s).
std::size_t step_sample_count(double fs, double duration_s) {
  const std::size_t count = static_cast<std::size_t>(std::ceil(duration_s * fs)) + 1;
  if (count > 20'000'000) throw InputError("sample_rate_hz", format_shortest(fs) + " Hz gives more than 2e7 samples for the step");
  return count;
}

// The simulated step, `count` samples at fs: 0 at sample 0, rate from sample 1 (a ramp over the
// first sample), by the exact discretization of the chain's state space.
StepTrace simulated_step(const StateSpace& ss, double rate_dps, double fs, std::size_t count) {
  std::vector<double> in(count, rate_dps);
  in[0] = 0.0;
  StepTrace r;
  r.time_s.resize(count);
  for (std::size_t k = 0; k < count; ++k) r.time_s[k] = static_cast<double>(k) / fs;
  const Eigen::MatrixXd y = detail::simulate_exact(ss, in, fs);
  r.output_v.resize(count);
  for (std::size_t k = 0; k < count; ++k) r.output_v[k] = y(0, static_cast<Eigen::Index>(k));
  r.sample_rate_hz = fs;
  r.duration_s = static_cast<double>(count - 1) / fs;
  return r;
}

// The step's figures, simulated at fs for duration_s (0: the default), with the simulation's
// samples kept when `keep_samples`.
StepComparison step_of(const Chain& chain, double rate_dps, double fs, double duration_s, bool keep_samples) {
  const Design& design = chain.design();
  check_step_rate(rate_dps);
  if (fs == 0.0) fs = 1e5;
  check_step_fs(fs);
  const StateSpace& ss = chain.state_space();
  StepComparison r;
  r.rate_dps = rate_dps;
  r.sample_rate_hz = fs;
  const Eigen::VectorXd x0 = detail::steady_state(ss, 0.0), xf = detail::steady_state(ss, rate_dps);
  r.initial_v = ss.c.row(0).dot(x0) + ss.d(0, 0);
  r.final_v = ss.c.row(0).dot(xf) + ss.d(0, 0) + ss.d(0, 1) * rate_dps;
  if (!(std::abs(r.final_v - r.initial_v) > 1e-12 * std::max(1.0, std::abs(r.initial_v))))
    throw InputError(design.file + ": the output has no DC response to a rate step (AC-coupled?): step metrics are undefined");
  // Duration: 25 time constants of the slowest pole, at least 100 samples.
  const Eigen::VectorXcd ev = ss.a.eigenvalues();
  double slowest = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < ev.size(); ++i) slowest = std::min(slowest, std::abs(ev(i).real()));
  if (!(slowest > 0.0) || !std::isfinite(slowest)) slowest = 1.0;
  if (!(duration_s >= 0.0) || !std::isfinite(duration_s))
    throw InputError("duration_s", "must be >= 0 s and finite, got " + format_shortest(duration_s));
  const std::size_t count = step_sample_count(fs, duration_s > 0.0 ? duration_s : std::max(25.0 / slowest, 100.0 / fs));

  // Simulated: the sampled step.
  StepTrace sim = simulated_step(ss, rate_dps, fs, count);
  r.duration_s = sim.duration_s;
  r.simulated = step_metrics(sim.time_s, sim.output_v, r.initial_v, r.final_v);
  if (keep_samples) {
    r.time_s = std::move(sim.time_s);
    r.output_v = std::move(sim.output_v);
  }

  // Analytic: ideal step at t = 0.
  const double span = r.final_v - r.initial_v;
  std::function<double(double)> f;
  const std::size_t grid = 200'000;
  std::vector<double> tg(grid + 1), sg(grid + 1);
  const double dt = r.duration_s / static_cast<double>(grid);
  if (chain.closed_form()) {
    // Eq. 4.13: two real poles at the closed-form f_mid and f_out.
    const ClosedForm& cf = *chain.closed_form();
    const double p1 = two_pi * cf.f_mid_hz, p2 = two_pi * cf.f_out_hz;
    if (std::abs(p1 - p2) < 1e-9 * std::max(p1, p2))
      f = [p1](double tt) { return 1.0 - (1.0 + p1 * tt) * std::exp(-p1 * tt); };
    else
      f = [p1, p2](double tt) { return 1.0 - (p2 * std::exp(-p1 * tt) - p1 * std::exp(-p2 * tt)) / (p2 - p1); };
    for (std::size_t i = 0; i <= grid; ++i) {
      tg[i] = static_cast<double>(i) * dt;
      sg[i] = f(tg[i]);
    }
    r.analytic_method = StepMethod::closed_form;
  } else {
    // Eq. 4.14: x(t) = xf + exp(A t)(x0 - xf), y = C x + D u after the step.
    const double yd = ss.d(0, 0) + ss.d(0, 1) * rate_dps;
    const Eigen::VectorXd c0 = ss.c.row(0).transpose();
    const Eigen::VectorXd e0 = x0 - xf;
    const Eigen::MatrixXd a = ss.a;
    const double vi = r.initial_v;
    f = [a, c0, e0, xf, yd, vi, span](double tt) {
      const Eigen::MatrixXd e = (a * tt).exp();
      return (c0.dot(xf + e * e0) + yd - vi) / span;
    };
    const Eigen::MatrixXd step = (ss.a * dt).exp();
    Eigen::VectorXd e = e0;
    for (std::size_t i = 0; i <= grid; ++i) {
      tg[i] = static_cast<double>(i) * dt;
      // The instant after the step (D feeds the rate through at once).
      sg[i] = (c0.dot(xf + e) + yd - vi) / span;
      e = step * e;
    }
    r.analytic_method = StepMethod::state_space;
  }
  r.analytic = metrics_refined(tg, sg, f);
  // Eq. 4.15: a sample longer than a tenth of the rise time resolves the sampled step, not the chain.
  if (const double rise = r.analytic.rise_time_s; rise > 0.0 && 1.0 / fs > step_resolution * rise)
    r.warnings.push_back(fmt::format("a sample ({:.4g} s at {:.4g} Hz) is longer than a tenth of the analytic rise time "
                                     "({:.4g} s): the simulated figures show the first sample's ramp and the sampling "
                                     "more than the chain; a sample rate of {:.4g} Hz or more resolves it (Eq. 4.15)",
                                     1.0 / fs, fs, rise, 1.0 / (step_resolution * rise)));
  return r;
}

}  // namespace

StepComparison step_response(const Chain& chain, double rate_dps, double fs, double duration_s) {
  return step_of(chain, rate_dps, fs, duration_s, true);
}

StepComparison step_figures(const Chain& chain, double rate_dps, double fs, double duration_s) {
  return step_of(chain, rate_dps, fs, duration_s, false);
}

StepTrace step_trace(const Chain& chain, const StepComparison& figures, double fs, double duration_s) {
  check_step_fs(fs);
  if (!(duration_s > 0.0) || !std::isfinite(duration_s))
    throw InputError("duration_s", "must be > 0 s and finite, got " + format_shortest(duration_s));
  return simulated_step(chain.state_space(), figures.rate_dps, fs, step_sample_count(fs, duration_s));
}


StepCurve step_curve(const Chain& chain, double rate_dps, double duration_s, std::size_t points) {
  check_step_rate(rate_dps);
  if (!(duration_s > 0.0) || !std::isfinite(duration_s))
    throw InputError("duration_s", "must be > 0 s and finite, got " + format_shortest(duration_s));
  if (points < 2 || points > 1'000'000)
    throw InputError("points", "must be in [2, 1e6], got " + std::to_string(points));
  const StateSpace& ss = chain.state_space();
  const Eigen::VectorXd x0 = detail::steady_state(ss, 0.0), xf = detail::steady_state(ss, rate_dps);
  const double dt = duration_s / static_cast<double>(points - 1);
  const Eigen::MatrixXd phi = (ss.a * dt).exp();  // Eq. 4.14, one step of dt
  const Eigen::VectorXd c0 = ss.c.row(0).transpose();
  const double yd = ss.d(0, 0) + ss.d(0, 1) * rate_dps;
  StepCurve r;
  r.time_s.resize(points);
  r.output_v.resize(points);
  Eigen::VectorXd e = x0 - xf;
  for (std::size_t k = 0; k < points; ++k) {
    r.time_s[k] = static_cast<double>(k) * dt;
    r.output_v[k] = c0.dot(xf + e) + yd;
    e = phi * e;
  }
  return r;
}

}  // namespace gyrochain
