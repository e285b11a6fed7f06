// Tests of the step analysis: simulated and analytic metrics, and the errors' parameter names.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gyrochain/error.hpp"
#include "gyrochain/step.hpp"
#include "gyrochain/transfer.hpp"
#include "gyrochain/units.hpp"
#include "test_util.hpp"
#include "design_shortcuts.hpp"

using namespace gyrochain;
using gyrochain::test::source_path;

namespace {

Design design(const std::string& name) { return load_design(source_path("designs/" + name + ".json")); }

std::string parameter_of(const Design& d, double rate_dps, double fs) {
  try {
    (void)step_response(d, rate_dps, fs);
  } catch (const InputError& e) {
    return e.parameter();
  }
  return "no error";
}

}  // namespace

TEST_CASE("step command: simulated and analytic metrics agree", "[step]") {
  const StepComparison s = step_response(design("adxrs150"), 100.0, 1e5);
  CHECK(s.analytic_method == StepMethod::closed_form);
  CHECK(s.final_v - s.initial_v == Approx(1.25).epsilon(1e-9));
  // Sampled step = ideal step delayed by half a sample (to first order).
  CHECK(s.simulated.delay_s - s.analytic.delay_s == Approx(0.5e-5).epsilon(0.02));
  CHECK(s.simulated.rise_time_s == Approx(s.analytic.rise_time_s).epsilon(1e-5));
  CHECK(s.simulated.settling_time_s == Approx(s.analytic.settling_time_s).epsilon(1e-3));
  CHECK(s.analytic.overshoot_percent == 0.0);
  // One pole at f_out alone would rise in 2.2/(2 pi f_out); the CMID pole adds a little.
  const ClosedForm cf = closed_form(design("adxrs150"));
  CHECK(s.analytic.rise_time_s > 2.197 / (two_pi * cf.f_out_hz));
  CHECK(s.analytic.rise_time_s < 1.1 * 2.197 / (two_pi * cf.f_out_hz));
  // The general (state-space) path on a design with stages gives the same kind of numbers.
  const StepComparison g = step_response(design("adxrs150_adc"), 100.0, 1e5);
  CHECK(g.analytic_method == StepMethod::state_space);
  CHECK(g.simulated.rise_time_s == Approx(g.analytic.rise_time_s).epsilon(1e-4));
  CHECK(g.analytic.delay_s > s.analytic.delay_s);  // the anti-alias pole adds delay
}

TEST_CASE("step_metrics: crossings interpolated between samples", "[step]") {
  // A linear rise 0 -> 1 over [0, 1] s, then held: delay 0.5 s, rise 0.8 s, settles at 0.98 s.
  std::vector<double> t, y;
  for (int k = 0; k <= 200; ++k) {
    t.push_back(k * 0.01);
    y.push_back(std::min(1.0, k * 0.01));
  }
  const StepMetrics m = step_metrics(t, y, 0.0, 1.0);
  CHECK(m.delay_s == Approx(0.5).epsilon(1e-9));
  CHECK(m.rise_time_s == Approx(0.8).epsilon(1e-9));
  CHECK(m.settling_time_s == Approx(0.98).epsilon(1e-9));
  CHECK(m.overshoot_percent == 0.0);
  CHECK_THROWS_AS(step_metrics(t, y, 1.0, 1.0), NumericalError);
}

TEST_CASE("step input errors name the library parameter", "[step]") {
  const Design d = design("adxrs150");
  CHECK_THROWS_AS(step_response(d, 0.0), InputError);
  CHECK(parameter_of(d, 0.0, 0.0) == "rate_dps");
  CHECK(parameter_of(d, 2e5, 0.0) == "rate_dps");
  CHECK(parameter_of(d, 100.0, -1.0) == "sample_rate_hz");
  CHECK(parameter_of(d, 100.0, 2e9) == "sample_rate_hz");
}

TEST_CASE("step_curve: the exact discretization of the ideal step (Eq. 4.14)", "[step]") {
  // Two-pole chain: Eq. 4.13's closed form at every point.
  const Design d = design("adxrs150");
  const ClosedForm cf = closed_form(d);
  const StepComparison s = step_response(d, 100.0);
  const double p1 = two_pi * cf.f_mid_hz, p2 = two_pi * cf.f_out_hz;
  const StepCurve c = step_curve(d, 100.0, 0.05, 501);
  REQUIRE(c.time_s.size() == 501);
  REQUIRE(c.output_v.size() == 501);
  CHECK(c.time_s.back() == Approx(0.05).epsilon(1e-15));
  for (std::size_t k = 0; k < c.time_s.size(); k += 50) {
    const double t = c.time_s[k];
    const double bracket = 1.0 - (p2 * std::exp(-p1 * t) - p1 * std::exp(-p2 * t)) / (p2 - p1);
    CHECK(c.output_v[k] == Approx(s.initial_v + (s.final_v - s.initial_v) * bracket).epsilon(1e-9));
  }
  CHECK(c.output_v.front() == Approx(s.initial_v).epsilon(1e-12));
  // With stages (state-space path): it ends at the DC value and crosses 50 % at the analytic delay.
  const Design g = design("adxrs150_adc");
  const StepComparison gs = step_response(g, 100.0);
  const StepCurve gc = step_curve(g, 100.0, 20.0 * gs.analytic.delay_s, 20001);
  CHECK(gc.output_v.back() == Approx(gs.final_v).epsilon(1e-6));
  const double half = 0.5 * (gs.initial_v + gs.final_v);
  std::size_t k = 0;
  while ((gc.output_v[k] - half) * (gs.final_v - gs.initial_v) < 0.0) ++k;
  CHECK(gc.time_s[k] == Approx(gs.analytic.delay_s).margin(gc.time_s[1]));
  // Errors name the library parameter.
  CHECK_THROWS_AS(step_curve(d, 0.0, 0.05, 100), InputError);
  CHECK_THROWS_AS(step_curve(d, 100.0, 0.0, 100), InputError);
  CHECK_THROWS_AS(step_curve(d, 100.0, 0.05, 1), InputError);
}

TEST_CASE("the analytic step's method: an enum, named in the text and --json as closed_form and state_space", "[step]") {
  CHECK(to_string(StepMethod::closed_form) == "closed_form");
  CHECK(to_string(StepMethod::state_space) == "state_space");
}

TEST_CASE("step_figures and step_trace: the step derived once, its samples at another rate", "[step]") {
  // The report's use: the figures at the default rate, then the curve at its own fs and span. Each
  // half is bit for bit what step_response gives, without deriving the figures twice.
  for (const char* name : {"adxrs150", "adxrs150_adc"}) {
    INFO(name);
    const Chain c = make_chain(design(name));
    const StepComparison whole = step_response(c, 50.0);
    const StepComparison figures = step_figures(c, 50.0);
    CHECK(figures.time_s.empty());
    CHECK(figures.output_v.empty());
    CHECK(figures.duration_s == whole.duration_s);
    CHECK(figures.initial_v == whole.initial_v);
    CHECK(figures.final_v == whole.final_v);
    CHECK(figures.simulated.settling_time_s == whole.simulated.settling_time_s);
    CHECK(figures.simulated.rise_time_s == whole.simulated.rise_time_s);
    CHECK(figures.analytic.settling_time_s == whole.analytic.settling_time_s);
    CHECK(figures.analytic.overshoot_percent == whole.analytic.overshoot_percent);
    CHECK(figures.analytic_method == whole.analytic_method);
    const double fs = 7e3, span = 3.0 * figures.analytic.settling_time_s;
    const StepComparison other = step_response(c, 50.0, fs, span);
    const StepTrace trace = step_trace(c, figures, fs, span);
    CHECK(trace.sample_rate_hz == fs);
    CHECK(trace.duration_s == other.duration_s);
    CHECK(trace.time_s == other.time_s);
    CHECK(trace.output_v == other.output_v);
    CHECK(trace.output_v.front() == Approx(figures.initial_v).epsilon(1e-12));
    CHECK(trace.output_v.back() == Approx(figures.final_v).epsilon(1e-3));
  }
  const Chain c = make_chain(design("adxrs150"));
  const StepComparison figures = step_figures(c, 50.0);
  CHECK_THROWS_AS(step_trace(c, figures, 0.0, 1.0), InputError);
  CHECK_THROWS_AS(step_trace(c, figures, 1e3, 0.0), InputError);
  CHECK_THROWS_AS(step_trace(c, figures, 1e9, 1.0), InputError);  // 1e9 samples
}
