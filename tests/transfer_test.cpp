// Cross-checks of the chain's transfer function: closed form vs netlist solver vs ngspice.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gyrochain/adc_budget.hpp"
#include "gyrochain/closed_form.hpp"
#include "gyrochain/design.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/netlist.hpp"
#include "gyrochain/transfer.hpp"
#include "gyrochain/units.hpp"
#include "bandwidth_search.hpp"
#include "test_util.hpp"
#include "design_shortcuts.hpp"

using namespace gyrochain;
using gyrochain::test::source_path;

namespace {

double rel(double a, double b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-300); }

}  // namespace

TEST_CASE("closed form matches the netlist solver to 1e-9 on every design without stages",
          "[transfer]") {
  int checked = 0;
  for (const auto& path : gyrochain::test::shipped_designs()) {
    const Design d = load_design(path);
    if (!d.stages.empty()) continue;
    INFO(path);
    ++checked;
    const ClosedForm cf = closed_form(d);
    const ChainSummary s = summarize(d);
    CHECK(rel(s.sensitivity_v_per_dps, cf.sensitivity_v_per_dps) < 1e-9);
    CHECK(rel(s.null_v, cf.null_v) < 1e-9);
    CHECK(rel(s.bandwidth_hz, cf.bandwidth_hz) < 1e-9);
    REQUIRE(s.poles_hz.size() == 2);
    CHECK(rel(s.poles_hz[0], std::min(cf.f_mid_hz, cf.f_out_hz)) < 1e-9);
    CHECK(rel(s.poles_hz[1], std::max(cf.f_mid_hz, cf.f_out_hz)) < 1e-9);
    CHECK(rel(s.range_min_dps, cf.range_min_dps) < 1e-9);
    CHECK(rel(s.range_max_dps, cf.range_max_dps) < 1e-9);
    REQUIRE(s.noise_bandwidth_hz.has_value());
    CHECK(rel(*s.noise_bandwidth_hz, cf.enbw_hz) < 1e-9);
    // The response at any frequency is the two-pole product (Eq. 1.7).
    const Transfer tf(chain_state_space(d));
    for (double f : {0.1, 1.0, 39.0, 100.0, 353.0, 1e3, 1e4}) {
      const std::complex<double> s_mid(0.0, f / cf.f_mid_hz), s_out(0.0, f / cf.f_out_hz);
      const std::complex<double> h =
          cf.sensitivity_v_per_dps / ((1.0 + s_mid) * (1.0 + s_out));
      CHECK(std::abs(tf.response(f) - h) < 1e-9 * std::abs(h));
    }
  }
  CHECK(checked >= 5);
}

TEST_CASE("the paper's ADXRS150 figures", "[transfer]") {
  const Design d = load_design(source_path("designs/adxrs150.json"));
  const ChainSummary s = summarize(d);
  CHECK(s.sensitivity_v_per_dps == Approx(0.0125).epsilon(1e-12));
  CHECK(s.null_v == Approx(2.5).epsilon(1e-12));
  // 1/(2 pi 4.5 kOhm 100 nF) and 1/(2 pi 180 kOhm 22 nF), computed here independently.
  CHECK(s.f_mid_hz == Approx(1.0 / (2.0 * M_PI * 4500.0 * 100e-9)).epsilon(1e-12));
  CHECK(s.f_out_hz == Approx(1.0 / (2.0 * M_PI * 180e3 * 22e-9)).epsilon(1e-12));
  CHECK(std::round(s.f_mid_hz * 10.0) / 10.0 == 353.7);
  CHECK(std::round(s.f_out_hz * 100.0) / 100.0 == 40.19);
  CHECK(std::round(s.bandwidth_hz * 100.0) / 100.0 == 39.69);
  CHECK(s.range_min_dps == Approx(-180.0).epsilon(1e-12));
  CHECK(s.range_max_dps == Approx(180.0).epsilon(1e-12));
  // |H(f_bw)| is 1/sqrt(2) of the DC gain.
  const Transfer tf(chain_state_space(d));
  CHECK(std::abs(tf.response(s.bandwidth_hz)) / 0.0125 == Approx(1.0 / std::sqrt(2.0)).epsilon(1e-12));
  // f_mid < 10 f_out: the design carries the warning.
  REQUIRE_FALSE(s.warnings.empty());
  CHECK_THAT(s.warnings[0], Catch::Contains("f_mid"));
}

TEST_CASE("REXT and RNULL change sensitivity and null as Eq. 1.2-1.4 say", "[transfer]") {
  const Design ext = load_design(source_path("designs/adxrs150_range_extended.json"));
  const double rp = 180e3 * 330e3 / (180e3 + 330e3);
  CHECK(summarize(ext).sensitivity_v_per_dps == Approx(0.0125 * rp / 180e3).epsilon(1e-12));
  CHECK(summarize(ext).f_out_hz == Approx(1.0 / (2.0 * M_PI * rp * 22e-9)).epsilon(1e-12));
  const Design asym = load_design(source_path("designs/adxrs150_asymmetric.json"));
  // RNULL 360 kOhm to the 5 V supply: the null falls by 2.5 V x 180k/360k = 1.25 V.
  CHECK(summarize(asym).null_v == Approx(1.25).epsilon(1e-12));
  CHECK(summarize(asym).range_min_dps == Approx(-80.0).epsilon(1e-12));
  CHECK(summarize(asym).range_max_dps == Approx(280.0).epsilon(1e-12));
  // Paper Eq. 2: RNULL = 2.5 x 180000 / (V_NULL0 - V_NULL1); 4.5 MOhm to the supply moves 0.1 V.
  Design d = load_design(source_path("designs/adxrs150.json"));
  d.rnull = Component{2.5 * 180000.0 / 0.1, 0.01, ""};
  d.rnull_to = NullRail::supply;
  CHECK(summarize(d).null_v == Approx(2.4).epsilon(1e-12));
  d.rnull_to = NullRail::gnd;
  CHECK(summarize(d).null_v == Approx(2.6).epsilon(1e-12));
}

TEST_CASE("RSEN spread moves the CMID pole, not the trimmed sensitivity", "[transfer]") {
  Design d = load_design(source_path("designs/adxrs150.json"));
  d.part.internal("RSEN1").value = 9e3 * 1.35;
  d.part.internal("RSEN2").value = 9e3 * 0.65;
  const ChainSummary s = summarize(d);
  CHECK(s.sensitivity_v_per_dps == Approx(0.0125).epsilon(1e-12));
  const double rsen = 12150.0 * 5850.0 / 18000.0;
  CHECK(s.f_mid_hz == Approx(1.0 / (2.0 * M_PI * rsen * 100e-9)).epsilon(1e-12));
}

TEST_CASE("group delay is minus the derivative of the phase", "[transfer]") {
  for (const auto& path : gyrochain::test::shipped_designs()) {
    INFO(path);
    const Transfer tf(chain_state_space(load_design(path)));
    for (double f : {1.0, 30.0, 200.0, 2000.0}) {
      const double h = f * 1e-5;
      const double dphi = std::arg(tf.response(f + h) / tf.response(f - h)) / (2.0 * two_pi * h);
      CHECK(tf.group_delay_s(f) == Approx(-dphi).epsilon(1e-6));
    }
  }
}

TEST_CASE("noise bandwidth equals the integral of |H/H0|^2", "[transfer]") {
  const Transfer tf(chain_state_space(load_design(source_path("designs/adxrs150_adc.json"))));
  const double h0 = std::abs(tf.response(0.0));
  // Integrate on log f (trapezoid over 1e-3 Hz .. 1e8 Hz, 2000 points per decade).
  double sum = 0.0;
  const int n = 22000;
  double fprev = 1e-3, gprev = std::norm(tf.response(fprev) / h0);
  for (int i = 1; i <= n; ++i) {
    const double f = 1e-3 * std::pow(10.0, 11.0 * i / n);
    const double g = std::norm(tf.response(f) / h0);
    sum += 0.5 * (g + gprev) * (f - fprev);
    fprev = f;
    gprev = g;
  }
  sum += 1e-3;  // the flat part below 1e-3 Hz
  REQUIRE(tf.noise_bandwidth_hz().has_value());
  CHECK(*tf.noise_bandwidth_hz() == Approx(sum).epsilon(1e-5));
}

TEST_CASE("sweeps: log spacing, unwrapped phase, bad limits", "[transfer]") {
  const Transfer tf(chain_state_space(load_design(source_path("designs/adxrs150_adc.json"))));
  const auto pts = sweep(tf, 0.1, 1e7, 81);
  REQUIRE(pts.size() == 81);
  CHECK(pts.front().frequency_hz == 0.1);
  CHECK(pts.back().frequency_hz == 1e7);
  CHECK(pts[40].frequency_hz == Approx(std::sqrt(0.1 * 1e7)).epsilon(1e-12));
  for (std::size_t i = 1; i < pts.size(); ++i) CHECK(pts[i].phase_deg < pts[i - 1].phase_deg + 1e-9);
  // Four poles: the phase runs past -180 degrees without wrapping back.
  CHECK(pts.back().phase_deg < -300.0);
  CHECK(pts.front().magnitude_db == Approx(20.0 * std::log10(pts.front().gain_v_per_dps)));
  // Errors name the library's parameters (the CLI maps them to its flags).
  auto parameter_of = [&](double from, double to, long points) {
    try {
      sweep(tf, from, to, points);
    } catch (const InputError& e) {
      return e.parameter() + ": " + e.detail();
    }
    return std::string("no error");
  };
  CHECK(parameter_of(10.0, 1.0, 5) == "from_hz: must not exceed to_hz (10 Hz > 1 Hz)");
  CHECK(parameter_of(0.0, 1.0, 5) == "from_hz: must be > 0 Hz, got 0");
  CHECK(parameter_of(1.0, -1.0, 5) == "to_hz: must be > 0 Hz, got -1");
  CHECK(parameter_of(1.0, 10.0, 0) == "points: must be >= 1, got 0");
  CHECK(parameter_of(1.0, 10.0, 1) == "points: 1 point needs from_hz equal to to_hz");
}

TEST_CASE("an AC-coupling capacitor gives a band-pass measured from its peak", "[transfer]") {
  const std::string text = R"({"part": "adxrs150", "external": {"cmid": "100n", "cout": "22n"},
    "stages": [{"type": "capacitor", "name": "CAC", "nodes": ["rateout", "ac"], "value": "10u"},
               {"type": "resistor", "name": "RAC", "nodes": ["ac", "gnd"], "value": "100k"}],
    "output": "ac"})";
  const Design d = parse_design(text, source_path("designs/inline.json"));
  const ChainSummary s = summarize(d);
  CHECK(std::fabs(s.sensitivity_v_per_dps) < 1e-12);  // no DC gain
  CHECK(std::fabs(s.null_v) < 1e-12);                 // the capacitor blocks the 2.5 V null
  const Transfer tf(chain_state_space(d));
  // High-pass corner 1/(2 pi 100k 10u) = 0.159 Hz; the peak gain is about S.
  CHECK(std::abs(tf.response(5.0)) == Approx(0.0125).epsilon(0.02));
  CHECK(s.bandwidth_hz == Approx(39.69).epsilon(0.01));
}

namespace {

// The AC-coupled chain of docs/theory.md Eq. 2.8a: H(s) = S a b s/((s + a)(s + b)(s + c)).
struct AcCoupled {
  double k, a, b, c;  // k = S a b (V/(deg/s) rad^2/s^2), poles (rad/s)
  double power(double w) const {  // |H(jw)|^2
    const double x = w * w;
    return k * k * x / ((x + a * a) * (x + b * b) * (x + c * c));
  }
  double peak_w() const {  // positive root of 2x^3 + (a^2 + b^2 + c^2) x^2 - a^2 b^2 c^2 = 0
    const double s2 = a * a + b * b + c * c, p = a * a * b * b * c * c;
    double lo = 0.0, hi = std::max({a, b, c}) * std::max({a, b, c});
    for (int i = 0; i < 300; ++i) {
      const double x = 0.5 * (lo + hi);
      (2.0 * x * x * x + s2 * x * x - p < 0.0 ? lo : hi) = x;
    }
    return std::sqrt(0.5 * (lo + hi));
  }
  double enbw_hz() const {  // Eq. 2.8 with C P C^T = k^2/(2(a+b)(b+c)(c+a))
    return k * k / (2.0 * (a + b) * (b + c) * (c + a)) / 2.0 / power(peak_w());
  }
  double upper_3db_hz() const {  // |H|^2 = peak/2 above the peak, by bisection on ln w
    const double target = 0.5 * power(peak_w());
    double lo = std::log(peak_w()), hi = std::log(1e3 * std::max({a, b, c}));
    for (int i = 0; i < 300; ++i) {
      const double m = 0.5 * (lo + hi);
      (power(std::exp(m)) > target ? lo : hi) = m;
    }
    return std::exp(0.5 * (lo + hi)) / two_pi;
  }
};

AcCoupled ac_coupled_closed_form(const Design& d, double rc_s) {
  const ClosedForm cf = closed_form(d);
  const double a = two_pi * cf.f_mid_hz, b = two_pi * cf.f_out_hz;
  return {cf.sensitivity_v_per_dps * a * b, a, b, 1.0 / rc_s};
}

}  // namespace

TEST_CASE("AC coupling: bandwidth and noise referenced to the refined passband peak (Eq. 2.7a, 2.8a)",
          "[transfer]") {
  const Design d = load_design(source_path("tests/data/adxrs150_ac_coupled.json"));
  const AcCoupled cf = ac_coupled_closed_form(d, 100e3 * 1e-6);
  const Transfer tf(chain_state_space(d));
  const GainReference ref = tf.gain_reference();
  REQUIRE(ref.peak());
  CHECK(rel(ref.frequency_hz, cf.peak_w() / two_pi) < 1e-6);  // the maximum is flat in f
  CHECK(rel(ref.gain_v_per_dps, std::sqrt(cf.power(cf.peak_w()))) < 1e-12);
  REQUIRE(tf.noise_bandwidth_hz().has_value());
  CHECK(rel(*tf.noise_bandwidth_hz(), cf.enbw_hz()) < 1e-9);
  CHECK(rel(tf.bandwidth_hz(), cf.upper_3db_hz()) < 1e-9);

  const ChainSummary s = summarize(d);
  CHECK(s.gain_reference.peak());
  REQUIRE(s.noise_rms_dps.has_value());
  CHECK(rel(*s.noise_rms_dps, d.part.noise_density_dps_per_rthz * std::sqrt(cf.enbw_hz())) < 1e-9);
  // The ADC budget's numerical bands use the same reference: together they make the ENBW.
  CHECK(rel(noise_bandwidth_below_hz(tf, 500.0) + noise_bandwidth_above_hz(tf, 500.0), cf.enbw_hz()) < 1e-6);
}

TEST_CASE("a chain with DC gain keeps H(0) as its reference", "[transfer]") {
  const Transfer tf(chain_state_space(load_design(source_path("designs/adxrs150.json"))));
  const GainReference ref = tf.gain_reference();
  CHECK_FALSE(ref.peak());
  CHECK(ref.gain_v_per_dps == Approx(0.0125).epsilon(1e-12));
}

TEST_CASE("a finite-gain op-amp buffer: the netlist gives A0/(1+A0)", "[transfer]") {
  const std::string text = R"({"part": "adxrs150", "external": {"cmid": "100n", "cout": "22n"},
    "stages": [{"type": "opamp", "name": "U1", "in_p": "rateout", "in_n": "b", "out": "b", "gain": 1000}],
    "output": "b"})";
  const ChainSummary s = summarize(parse_design(text, source_path("designs/inline.json")));
  CHECK(s.sensitivity_v_per_dps == Approx(0.0125 * 1000.0 / 1001.0).epsilon(1e-12));
  CHECK(s.null_v == Approx(2.5 * 1000.0 / 1001.0).epsilon(1e-12));
}

TEST_CASE("netlist solver against ngspice on every shipped design", "[transfer][ngspice]") {
  if (!gyrochain::test::have_program("ngspice")) {
    WARN("ngspice not found: install it (scripts/bootstrap does) to run this cross-check");
    FAIL("ngspice missing");
  }
  gyrochain::test::TempDir tmp;
  for (const auto& path : gyrochain::test::shipped_designs()) {
    INFO(path);
    const std::string deck = tmp.file("deck.cir"), data = tmp.file("ac.txt");
    std::string out;
    REQUIRE(gyrochain::test::run_command(std::string(GYROCHAIN_CLI) + " spice " + path +
                                             " --ac 0.1:1e9:10 --wrdata " + data + " --out " + deck,
                                         out) == 0);
    REQUIRE(gyrochain::test::run_command("ngspice -b " + deck + " >/dev/null 2>&1", out) == 0);
    std::ifstream in(data);
    std::string header;
    std::getline(in, header);
    const Transfer tf(chain_state_space(load_design(path)));
    int rows = 0;
    double worst = 0.0, worst_at_hz = 0.0, deepest_db = 0.0;
    double f = 0.0, re = 0.0, im = 0.0;
    while (in >> f >> re >> im) {
      ++rows;
      const std::complex<double> hs(re, im), h = tf.response(f);
      const double e = std::abs(hs / h - 1.0);  // complex relative error: gain and phase at once
      if (e > worst) worst = e, worst_at_hz = f;
      deepest_db = std::min(deepest_db, 20.0 * std::log10(std::abs(h) / std::fabs(tf.dc_gain())));
    }
    // 0.1 Hz to 1 GHz, 10 a decade: every design reaches -250 dB there, most -300 dB (issue 14
    // item 3). The deck's VCVS gain of 1e12 leaves about 1e-11; 1e-9 is the issue's bound.
    INFO("worst " << worst << " at " << worst_at_hz << " Hz; deepest " << deepest_db << " dB");
    CHECK(rows == 101);
    CHECK(worst < 1e-9);
    CHECK(deepest_db < -250.0);
  }
}

TEST_CASE("a long sweep equals a sequential unwrap and the streamed sweep, point for point", "[transfer]") {
  const Transfer tf(chain_state_space(load_design(source_path("designs/adxrs150_adc.json"))));
  const long n = 20001;
  const auto pts = sweep(tf, 0.1, 1e7, n);
  double prev = 0.0;
  for (long i = 0; i < n; ++i) {
    const double f = pts[static_cast<std::size_t>(i)].frequency_hz;
    double ph = to_deg(std::arg(tf.response(f)));
    if (i > 0) ph -= 360.0 * std::round((ph - prev) / 360.0);
    prev = ph;
    REQUIRE(pts[static_cast<std::size_t>(i)].phase_deg == Approx(ph).margin(1e-9));
  }
  CHECK(pts.back().phase_deg < -300.0);
  std::vector<ResponsePoint> streamed;
  auto sink = [](void* ctx, const ResponsePoint* p, std::size_t count) {
    auto& v = *static_cast<std::vector<ResponsePoint>*>(ctx);
    v.insert(v.end(), p, p + count);
  };
  sweep_blocks(tf, 0.1, 1e7, n, sink, &streamed, 777);
  REQUIRE(streamed.size() == pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    REQUIRE(streamed[i].frequency_hz == pts[i].frequency_hz);
    REQUIRE(streamed[i].gain_v_per_dps == pts[i].gain_v_per_dps);
    REQUIRE(streamed[i].phase_deg == pts[i].phase_deg);
    REQUIRE(streamed[i].group_delay_s == pts[i].group_delay_s);
  }
}

TEST_CASE("the phase is continuous from 0 Hz whatever the sweep's start (Eq. 2.10)", "[transfer]") {
  for (const char* path : {"designs/adxrs150.json", "designs/adxrs150_adc.json"}) {
    INFO(path);
    const Transfer tf(chain_state_space(load_design(source_path(path))));
    // The reference: a dense sweep from far below every pole, unwrapped point to point.
    const auto from_low = sweep(tf, 1e-3, 1e4, 7001);
    const double at_1e4 = from_low.back().phase_deg;
    for (double start : {400.0, 1000.0, 5000.0}) {
      const auto pts = sweep(tf, start, 1e4, 11);
      INFO("start " << start << " Hz");
      CHECK(pts.back().phase_deg == Approx(at_1e4).margin(1e-6));
      CHECK(continuous_phase_deg(tf, 1e4) == Approx(at_1e4).margin(1e-6));
    }
  }
  // The two-pole design above both poles: near -180, never +180 (issue 13).
  const Transfer tf(chain_state_space(load_design(source_path("designs/adxrs150.json"))));
  const auto high = sweep(tf, 400.0, 1e4, 5);
  CHECK(high.front().phase_deg < -90.0);
  CHECK(high.back().phase_deg > -180.0);
  CHECK_THROWS_AS(continuous_phase_deg(tf, 0.0), InputError);
}

TEST_CASE("a coarse sweep's phase is continuous from 0 Hz at every point, not only the first (Eq. 2.10)",
          "[transfer]") {
  // Two points from 0.1 Hz to 1 kHz on the ADC design turn the phase by 229.6 degrees: unwrapped
  // point to point, 1 kHz read +130.4 deg (before the fix).
  for (const char* path : {"designs/adxrs150.json", "designs/adxrs150_adc.json", "designs/adxrs642_range.json"}) {
    INFO(path);
    const Transfer tf(chain_state_space(load_design(source_path(path))));
    for (long n : {2L, 3L, 7L}) {
      const auto pts = sweep(tf, 0.1, 1e5, n);
      for (const auto& p : pts) CHECK(p.phase_deg == Approx(continuous_phase_deg(tf, p.frequency_hz)).margin(1e-6));
    }
  }
}

TEST_CASE("the phase from DC is 0 at DC and differs from the phase by the sign of H(0) (Eq. 2.10)", "[transfer]") {
  for (const char* path : {"designs/adxrs150.json", "designs/adxrs150_adc.json", "designs/adxrs620.json"}) {
    INFO(path);
    const Transfer tf(chain_state_space(load_design(source_path(path))));
    CHECK(phase_from_dc_deg(tf, 1e-4) == Approx(0.0).margin(1e-3));
    const double sign_deg = tf.dc_gain() < 0.0 ? 180.0 : 0.0;
    for (double f : {1.0, 100.0, 1e4, 1e6}) {
      const double d = continuous_phase_deg(tf, f) - phase_from_dc_deg(tf, f) - sign_deg;
      CHECK(d - 360.0 * std::round(d / 360.0) == Approx(0.0).margin(1e-9));
    }
    CHECK(phase_from_dc_deg(tf, 1e6) < -90.0);  // lags grow monotonically: never wrapped to a lead
  }
  const Transfer ac(chain_state_space(load_design(source_path("tests/data/adxrs150_ac_coupled.json"))));
  CHECK_THROWS_AS(phase_from_dc_deg(ac, 10.0), InputError);
}

TEST_CASE("the response keeps its digits deep in the stop band: the two-pole chain's closed form to -277 dB (Eq. 2.9a)",
          "[transfer]") {
  // designs/adxrs150.json is the bare chain: H = S/((1 + jf/f_mid)(1 + jf/f_out)) exactly
  // (Eqs. 1.5, 1.6). The modal sum alone lost digits as |H| fell (6.8e-10 at 1 GHz, 5e-2 at
  // 1e8 Hz on the Sallen-Key design); the guarded sum and the direct solve keep ~1e-15.
  const Design d = load_design(source_path("designs/adxrs150.json"));
  const ClosedForm cf = closed_form(d);
  const Transfer tf(chain_state_space(d));
  double worst = 0.0;
  for (double f = 0.1; f < 1.01e9; f *= std::pow(10.0, 0.1)) {
    const std::complex<double> j(0.0, 1.0);
    const std::complex<double> h = cf.sensitivity_v_per_dps / ((1.0 + j * f / cf.f_mid_hz) * (1.0 + j * f / cf.f_out_hz));
    worst = std::max(worst, std::abs(tf.response(f) / h - 1.0));
  }
  CHECK(worst < 1e-13);
  // The derivative's path too: the group delay of two real poles, sum of tau/(1 + (w tau)^2).
  for (double f : {1.0, 1e3, 1e6, 1e9}) {
    const double w = 2.0 * std::acos(-1.0) * f;
    double gd = 0.0;
    for (double fp : {cf.f_mid_hz, cf.f_out_hz}) {
      const double tau = 1.0 / (2.0 * std::acos(-1.0) * fp);
      gd += tau / (1.0 + w * tau * w * tau);
    }
    CHECK(tf.group_delay_s(f) == Approx(gd).epsilon(1e-12));
  }
}

TEST_CASE("a capacitor from RATEOUT to ground: the bare chain's response, and ngspice's (Eq. 3.4a)",
          "[transfer][ngspice]") {
  // The part's output is an ideal source: the capacitor across it is no state and changes nothing.
  const std::string path = "tests/data/adxrs150_rateout_cap.json";
  const Design d = load_design(source_path(path));
  const StateSpace ss = chain_state_space(d);
  CHECK(std::find(ss.states.begin(), ss.states.end(), "CLOAD") == ss.states.end());
  const Transfer tf(ss), bare(chain_state_space(load_design(source_path("designs/adxrs150.json"))));
  const ChainSummary s = summarize(d), sb = summarize(load_design(source_path("designs/adxrs150.json")));
  CHECK(s.sensitivity_v_per_dps == Approx(sb.sensitivity_v_per_dps).epsilon(1e-12));
  CHECK(s.null_v == Approx(sb.null_v).epsilon(1e-12));
  CHECK(s.bandwidth_hz == Approx(sb.bandwidth_hz).epsilon(1e-12));
  for (const double f : {0.1, 10.0, 40.0, 1e3, 1e5})
    CHECK(std::abs(tf.response(f) / bare.response(f) - 1.0) < 1e-12);
  if (!gyrochain::test::have_program("ngspice")) {
    WARN("ngspice not found: install it (scripts/bootstrap does) to run this cross-check");
    FAIL("ngspice missing");
  }
  gyrochain::test::TempDir tmp;
  const std::string deck = tmp.file("deck.cir"), data = tmp.file("ac.txt");
  std::string out;
  REQUIRE(gyrochain::test::run_command(std::string(GYROCHAIN_CLI) + " spice " + source_path(path) +
                                           " --ac 0.1:1e6:10 --wrdata " + data + " --out " + deck,
                                       out) == 0);
  REQUIRE(gyrochain::test::run_command("ngspice -b " + deck + " >/dev/null 2>&1", out) == 0);
  std::ifstream in(data);
  std::string header;
  std::getline(in, header);
  int rows = 0;
  double worst = 0.0, f = 0.0, re = 0.0, im = 0.0;
  while (in >> f >> re >> im) {
    ++rows;
    worst = std::max(worst, std::abs(std::complex<double>(re, im) / tf.response(f) - 1.0));
  }
  INFO("worst " << worst);
  CHECK(rows == 71);
  CHECK(worst < 1e-9);
}

TEST_CASE("the -3 dB search stops at the crossing with the whole grid's result, bit for bit (Eq. 2.7)", "[transfer]") {
  // Transfer::bandwidth_hz passes the modal bound on |H| so that the search evaluates the grid only
  // up to the crossing, and the modal slope bound so that it skips the grid points below the
  // crossing that the bound shows above the -3 dB level; without them the whole grid (1e-3 of the
  // slowest to 1e3 of the fastest pole) is evaluated first. The band-pass (AC-coupled) design must
  // keep the whole grid's peak reference.
  std::vector<std::string> paths = gyrochain::test::shipped_designs();
  for (const char* f : {"adxrs150_ac_coupled.json", "adxrs150_buf_adc.json", "adxrs150_inverting.json",
                        "adxrs150_rateout_cap.json", "adxrs150_fourth_order.json"})
    paths.push_back(source_path(std::string("tests/data/") + f));
  for (const auto& path : paths) {
    INFO(path);
    const Transfer tf(chain_state_space(load_design(path)), 0);
    const auto [lo, hi] = detail::bandwidth_search_limits(tf.pole_magnitudes_hz());
    const auto whole_grid = detail::minus_3db_hz(lo, hi, [&tf](double f_hz) { return std::abs(tf.response(f_hz)); });
    REQUIRE(whole_grid);
    CHECK(tf.bandwidth_hz() == *whole_grid);
  }
}

TEST_CASE("a band-pass whose DC gain is 1e-12 of its peak is measured from the peak, not from DC (Eq. 2.7a)",
          "[transfer]") {
  // s/(s + w1) then w2/(s + w2), plus a 1e-12 feedthrough: |H(0)| = 1e-12, the passband ~1. The
  // bound on |H| must keep the search off its DC-referenced shortcut (a 0 bound would take it and
  // find no crossing).
  const double w1 = two_pi * 1.0, w2 = two_pi * 1000.0, eps = 1e-12;
  StateSpace ss;
  ss.a = Eigen::MatrixXd{{-w1, 0.0}, {-w2 * w1, -w2}};
  ss.b = Eigen::MatrixXd{{0.0, 1.0}, {0.0, w2}};
  ss.c = Eigen::MatrixXd{{0.0, 1.0}};
  ss.d = Eigen::MatrixXd{{0.0, eps}};
  ss.outputs = {"out"};
  const Transfer tf(ss, 0);
  const auto [lo, hi] = detail::bandwidth_search_limits(tf.pole_magnitudes_hz());
  const auto whole_grid = detail::minus_3db_hz(lo, hi, [&tf](double f_hz) { return std::abs(tf.response(f_hz)); });
  REQUIRE(whole_grid);
  CHECK(tf.bandwidth_hz() == *whole_grid);
  CHECK(std::fabs(tf.bandwidth_hz() / 1000.0 - 1.0) < 0.01);  // the upper corner of the band-pass
}
