// Tolerance analysis: reproducibility, paths, corners, percentiles, yield.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include "gyrochain/chain.hpp"
#include "gyrochain/design.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/netlist.hpp"
#include "gyrochain/tolerance.hpp"
#include "gyrochain/transfer.hpp"
#include "gyrochain/units.hpp"
#include "test_netlists.hpp"
#include "test_util.hpp"
#include "design_shortcuts.hpp"

#include <fmt/core.h>

using namespace gyrochain;

namespace {

Design load(const char* name) { return load_design(std::string(GYROCHAIN_SOURCE_DIR) + "/designs/" + name); }

void check_same(const ToleranceResult& a, const ToleranceResult& b) {
  for (std::size_t f = 0; f < tolerance_figure_count; ++f) {
    INFO("figure " << tolerance_figure_names()[f]);
    const auto &x = a.figures[f], &y = b.figures[f];
    CHECK(x.mean == y.mean);
    CHECK(x.std == y.std);
    CHECK(x.p01 == y.p01);
    CHECK(x.p50 == y.p50);
    CHECK(x.p99 == y.p99);
    CHECK(x.min == y.min);
    CHECK(x.max == y.max);
    CHECK(x.worst_low == y.worst_low);
    CHECK(x.worst_high == y.worst_high);
  }
  CHECK(a.yield_percent == b.yield_percent);
}

}  // namespace

TEST_CASE("tolerance: the same seed gives the same numbers on any thread count", "[tolerance]") {
  const Design d = load("adxrs150.json");
  ToleranceOptions o;
  o.trials = 50000;
  o.seed = 42;
  o.specs = {{2, 35.0, 45.0}};
  o.threads = 1;
  const ToleranceResult one = run_tolerance(d, o);
  o.threads = 2;
  const ToleranceResult two = run_tolerance(d, o);
  o.threads = 5;
  const ToleranceResult five = run_tolerance(d, o);
  check_same(one, two);
  check_same(one, five);
  o.seed = 43;
  CHECK(run_tolerance(d, o).figures[0].mean != one.figures[0].mean);
}

TEST_CASE("tolerance: percentiles interpolate the sorted trials (Eq. 7.13)", "[tolerance]") {
  const Design d = load("adxrs150.json");
  for (long long n : {1LL, 2LL, 101LL, 30001LL}) {
    INFO("trials " << n);
    ToleranceOptions o;
    o.trials = n;
    o.seed = 7;
    o.keep_values = true;
    const ToleranceResult r = run_tolerance(d, o);
    for (std::size_t f = 0; f < tolerance_figure_count; ++f) {
      std::vector<double> v = r.values[f];
      std::sort(v.begin(), v.end());
      auto at = [&](double p) {
        const double h = static_cast<double>(n - 1) * p;
        const auto lo = static_cast<std::size_t>(std::floor(h));
        return lo + 1 < v.size() ? v[lo] + (h - static_cast<double>(lo)) * (v[lo + 1] - v[lo]) : v[lo];
      };
      CHECK(r.figures[f].p01 == at(0.01));
      CHECK(r.figures[f].p50 == at(0.50));
      CHECK(r.figures[f].p99 == at(0.99));
      CHECK(r.figures[f].min == v.front());
      CHECK(r.figures[f].max == v.back());
    }
  }
}

TEST_CASE("tolerance: closed form and netlist paths agree trial by trial", "[tolerance]") {
  for (const char* file : {"adxrs150.json", "adxrs150_asymmetric.json", "adxrs150_range_extended.json"}) {
    const Design d = load(file);
    const std::size_t k = tolerance_parameters(d).size();
    std::vector<double> x(k);
    for (int trial = 0; trial < 20; ++trial) {
      for (std::size_t i = 0; i < k; ++i) x[i] = std::sin(1.7 * static_cast<double>(trial * 31 + static_cast<int>(i) * 7));
      const auto fast = tolerance_figures(d, x, false);
      const auto slow = tolerance_figures(d, x, true);
      for (std::size_t f = 0; f < tolerance_figure_count; ++f) {
        INFO(file << " trial " << trial << " " << tolerance_figure_names()[f]);
        CHECK(fast[f] == Approx(slow[f]).epsilon(1e-9).margin(1e-12));
      }
    }
    // Nominal: the same figures as summarize().
    const auto nom = tolerance_figures(d, std::vector<double>(k, 0.0), true);
    const ChainSummary s = summarize(d);
    CHECK(nom[0] == Approx(to_mv_per_dps(s.sensitivity_v_per_dps)).epsilon(1e-12));
    CHECK(nom[2] == Approx(s.bandwidth_hz).epsilon(1e-9));
    CHECK(nom[4] == Approx(s.rated.usable_min_dps).epsilon(1e-9));  // the usable range (Eq. 1.16)
    CHECK(nom[5] == Approx(s.rated.usable_max_dps).epsilon(1e-9));
  }
}

TEST_CASE("tolerance: RSEN spread moves the CMID pole, not the trimmed sensitivity", "[tolerance]") {
  Design d = load("adxrs150.json");
  // A perturbed copy keeps S0 because the demodulator trim is computed from its own RSEN.
  Design x = d;
  x.part.internal("RSEN1").value *= 1.35;
  x.part.internal("RSEN2").value *= 0.7;
  CHECK(summarize(x).sensitivity_v_per_dps == Approx(d.part.sensitivity_v_per_dps).epsilon(1e-9));
  CHECK(summarize(x).f_mid_hz != Approx(summarize(d).f_mid_hz).epsilon(1e-3));
  // A run with only the RSEN tolerances: no sensitivity spread, a wide f_mid spread.
  d.part.sensitivity_tolerance = 0.0;
  d.part.null_tolerance_v = 0.0;
  d.part.internal("ROUT").tolerance = 0.0;
  d.cmid.tolerance = 0.0;
  d.cout.tolerance = 0.0;
  REQUIRE(tolerance_parameters(d).size() == 2);
  ToleranceOptions o;
  o.trials = 2000;
  o.force_netlist = true;
  const ToleranceResult r = run_tolerance(d, o);
  CHECK(r.figures[0].std < 1e-12 * r.figures[0].mean);
  CHECK(r.figures[3].std > 0.05 * r.figures[3].mean);
}

TEST_CASE("tolerance: corners, statistics and yield on the ADXRS150", "[tolerance]") {
  const Design d = load("adxrs150.json");
  ToleranceOptions o;
  o.trials = 200000;
  o.seed = 3;
  // sensitivity uniform in 12.5 mV/(deg/s) +/-10 % (the figure is in mV/(deg/s)): half the trials within +/-5 %.
  o.specs = {{0, 12.5 * 0.95, 12.5 * 1.05}, {1, 2.2, 2.8}};
  const ToleranceResult r = run_tolerance(d, o);
  CHECK(r.method == TolerancePath::closed_form);
  CHECK(r.corner_method == CornerMethod::all_corners);
  CHECK(r.corners == 128);
  const auto& s = r.figures[0];
  CHECK(s.nominal == Approx(12.5));
  CHECK(s.worst_low == Approx(12.5 * 0.9).epsilon(1e-12));
  CHECK(s.worst_high == Approx(12.5 * 1.1).epsilon(1e-12));
  CHECK(s.min >= s.worst_low);
  CHECK(s.max <= s.worst_high);
  CHECK(std::fabs(s.mean - 12.5) < 4.0 * s.std / std::sqrt(200000.0));
  CHECK(s.std == Approx(12.5 * 0.1 / std::sqrt(3.0)).epsilon(0.01));  // uniform: hw/sqrt(3)
  CHECK(s.p50 == Approx(12.5).epsilon(0.002));
  CHECK(s.p01 == Approx(12.5 * (1.0 - 0.098)).epsilon(0.002));
  CHECK(s.p99 == Approx(12.5 * (1.0 + 0.098)).epsilon(0.002));
  CHECK(r.figures[1].worst_low == Approx(2.2).epsilon(1e-12));
  CHECK(r.figures[1].worst_high == Approx(2.8).epsilon(1e-12));
  REQUIRE(r.yield_percent);
  CHECK(r.spec_yield_percent[0] == Approx(50.0).margin(0.6));
  CHECK(r.spec_yield_percent[1] == 100.0);
  CHECK(*r.yield_percent == Approx(50.0).margin(0.6));
}

TEST_CASE("tolerance: the netlist path on a design with stages", "[tolerance]") {
  const Design d = load("adxrs150_adc.json");
  ToleranceOptions o;
  o.trials = 3000;
  const ToleranceResult r = run_tolerance(d, o);
  CHECK(r.method == TolerancePath::netlist);
  CHECK(r.parameters.size() == 11);
  CHECK(r.corners == 2048);
  const ChainSummary s = summarize(d);
  CHECK(r.figures[0].nominal == Approx(to_mv_per_dps(s.sensitivity_v_per_dps)).epsilon(1e-9));
  CHECK(r.figures[2].nominal == Approx(s.bandwidth_hz).epsilon(1e-9));
  CHECK(r.figures[2].worst_low < r.figures[2].p01);
  CHECK(r.figures[2].worst_high > r.figures[2].p99);
}

TEST_CASE("tolerance: bad options", "[tolerance]") {
  const Design d = load("adxrs150.json");
  ToleranceOptions o;
  o.trials = 0;
  CHECK_THROWS_AS(run_tolerance(d, o), InputError);
  CHECK_THROWS_WITH(run_tolerance(d, o), "trials: must be at least 1, got 0");
  o.trials = max_tolerance_trials + 1;
  CHECK_THROWS_WITH(run_tolerance(d, o), "trials: at most 10000000, got 10000001");
  o.trials = 10;
  o.specs = {{0, 2.0, 1.0}};
  CHECK_THROWS_AS(run_tolerance(d, o), InputError);
  CHECK_THROWS_AS(tolerance_figure_index("gain"), InputError);
  CHECK(tolerance_figure_index("bandwidth_hz") == 2);
  CHECK(tolerance_figure_index("sensitivity_mv_per_dps") == 0);
  // The old name of the sensitivity figure (in V/(deg/s)) is refused, naming the new one.
  CHECK_THROWS_WITH(tolerance_figure_index("sensitivity_v_per_dps"),
                    Catch::Contains("sensitivity_mv_per_dps, in mV/(deg/s)"));
}

TEST_CASE("tolerance: keep_values returns every trial, in trial order, whatever the thread count", "[tolerance]") {
  const Design d = load("adxrs150.json");
  const test::ThreadRuns runs = test::tolerance_on_one_and_two_threads(d, 5001, 11);
  ToleranceOptions o = runs.options;
  const ToleranceResult &one = runs.one, &two = runs.two;
  for (std::size_t f = 0; f < tolerance_figure_count; ++f) {
    INFO("figure " << tolerance_figure_names()[f]);
    REQUIRE(one.values[f].size() == 5001);
    CHECK(one.values[f] == two.values[f]);
    double sum = 0.0, mn = one.values[f][0], mx = one.values[f][0];
    for (double v : one.values[f]) {
      sum += v;
      mn = std::min(mn, v);
      mx = std::max(mx, v);
    }
    CHECK(sum / 5001.0 == Approx(one.figures[f].mean).epsilon(1e-12));
    CHECK(mn == one.figures[f].min);
    CHECK(mx == one.figures[f].max);
  }
  o.keep_values = false;
  CHECK(run_tolerance(d, o).values[0].empty());
}

// Issue 13 item 3: the range a tolerance run reports (and its specs test) is the chain's range,
// limited by every stage's swing and the ADC span at the output node (Eq. 8.2), on both paths.
TEST_CASE("tolerance: the range figures are the chain's range with the ADC span (Eq. 8.2)", "[tolerance]") {
  SECTION("netlist path, ADC behind a divider, every trial") {
    Design d = load("adxrs150_adc.json");
    d.simulation.adc->max_v = 2.5;  // (2.5 - 5/3 V)/(8.3 mV/(deg/s)) = 100 deg/s, inside RATEOUT's 180
    const ChainRange nominal = chain_range(d);
    REQUIRE(nominal.limit_max.kind == LimitKind::adc_input_span);  // the ADC, not RATEOUT, sets the top
    const auto params = tolerance_parameters(d);
    std::vector<double> x(params.size(), 0.0);
    Design copy = d;
    for (std::size_t i = 0; i < params.size(); ++i) {
      x[i] = i % 2 ? 0.7 : -0.4;
      const double f = 1.0 + x[i] * params[i].half_width;
      const std::string& n = params[i].name;
      if (n == "S0") copy.part.sensitivity_v_per_dps *= f;
      else if (n == "VNULL0") copy.part.null_v += x[i] * params[i].half_width;
      else if (n == "RSEN1") copy.part.internal("RSEN1").value *= f;
      else if (n == "RSEN2") copy.part.internal("RSEN2").value *= f;
      else if (n == "ROUT") copy.part.internal("ROUT").value *= f;
      else if (n == "CMID") copy.cmid.value *= f;
      else if (n == "COUT") copy.cout.value *= f;
      else
        for (auto& e : copy.stages)
          if (e.name == n) e.value *= f;
    }
    const auto fig = tolerance_figures(d, x);
    // The usable range (Eq. 1.16): the trial's swing within its rated range (+/-150 deg/s, no REXT).
    const RatedRange r = rated_range(copy, chain_range(copy)), nr = rated_range(d, nominal);
    REQUIRE(r.usable_min_dps > r.swing_min_dps);  // the rating sets the low side
    CHECK(fig[4] == Approx(r.usable_min_dps).epsilon(1e-9));
    CHECK(fig[5] == Approx(r.usable_max_dps).epsilon(1e-9));
    ToleranceOptions o;
    o.trials = 10;
    const ToleranceResult t = run_tolerance(d, o);
    CHECK(t.figures[4].nominal == Approx(nr.usable_min_dps).epsilon(1e-9));
    CHECK(t.figures[5].nominal == Approx(nr.usable_max_dps).epsilon(1e-9));
  }
  SECTION("closed-form path, ADC on RATEOUT") {
    Design d = load("adxrs150.json");
    d.simulation.adc = AdcSpec{12, 0.0, 3.3, 1000.0};
    const ChainRange nominal = chain_range(d);
    REQUIRE(nominal.max_dps < 100.0);  // (3.3 - 2.5 V)/12.5 mV/(deg/s) = 64 deg/s
    ToleranceOptions o;
    o.trials = 10;
    const ToleranceResult t = run_tolerance(d, o);
    CHECK(t.method == TolerancePath::closed_form);
    CHECK(t.figures[4].nominal == Approx(rated_range(d, nominal).usable_min_dps).epsilon(1e-9));  // Eq. 1.16
    CHECK(t.figures[5].nominal == Approx(nominal.max_dps).epsilon(1e-9));
    o.force_netlist = true;
    const ToleranceResult n = run_tolerance(d, o);
    CHECK(n.figures[5].nominal == Approx(nominal.max_dps).epsilon(1e-9));
  }
  SECTION("netlist path, an op-amp swing limits the range") {
    Design d = load("adxrs150_adc.json");
    d.simulation.adc.reset();
    for (auto& e : d.stages)
      if (e.name == "UBUF") e.swing_max_v = 3.0;
    const ChainRange nominal = chain_range(d);
    REQUIRE(limit_name(nominal.limit_max) == "UBUF swing");
    ToleranceOptions o;
    o.trials = 10;
    const ToleranceResult t = run_tolerance(d, o);
    CHECK(t.figures[5].nominal == Approx(nominal.max_dps).epsilon(1e-9));
  }
}

// Issue 26 item 1: tolerance's range figures were the swing range (e.g. +280 deg/s on the RNULL
// design adxrs150_asymmetric, rated +/-150), not the usable range info gives.
TEST_CASE("tolerance: the range figures are the usable range, each trial's swing within its rating (Eq. 1.16)",
          "[tolerance]") {
  for (const char* name : {"adxrs150_asymmetric.json", "adxrs150_range_extended.json", "adxrs620.json",
                           "adxrs150_adc.json", "adxrs401.json"}) {
    INFO(name);
    const Design d = load(name);
    const ChainSummary s = summarize(make_chain(d));
    ToleranceOptions o;
    o.trials = 50;
    for (bool netlist : {false, true}) {
      o.force_netlist = netlist;
      const ToleranceResult t = run_tolerance(d, o);
      CHECK(t.figures[4].nominal == Approx(s.rated.usable_min_dps).epsilon(1e-9));
      CHECK(t.figures[5].nominal == Approx(s.rated.usable_max_dps).epsilon(1e-9));
    }
    // One trial off nominal: the part's rating x ROUT/ROUT' at the trial's ROUT and REXT.
    const auto params = tolerance_parameters(d);
    std::vector<double> x(params.size(), 0.0);
    double rout = d.part.internal("ROUT").value, rext = d.rext ? d.rext->value : 0.0;
    for (std::size_t i = 0; i < params.size(); ++i) {
      x[i] = i % 2 ? -0.8 : 0.6;
      const double f = 1.0 + x[i] * params[i].half_width;
      if (params[i].name == "ROUT") rout *= f;
      if (params[i].name == "REXT") rext *= f;
    }
    const double rated = std::min(d.part.range_dps * rout / rout_eff_ohm(rout, rext), d.part.rate_limit_dps);  // Eq. 1.16
    const auto fig = tolerance_figures(d, x);
    CHECK(fig[4] >= -rated * (1.0 + 1e-12));
    CHECK(fig[5] <= rated * (1.0 + 1e-12));
    if (s.rated.usable_max_dps < s.rated.swing_max_dps) CHECK(fig[5] == Approx(rated).epsilon(1e-12));
  }
}

namespace {

Design parse(const std::string& text) {
  return parse_design(text, std::string(GYROCHAIN_SOURCE_DIR) + "/designs/inline.json");
}

}  // namespace

TEST_CASE("tolerance: normal draws have sigma = tolerance / k (Eq. 7.16)", "[tolerance]") {
  const Design d = load("adxrs150.json");
  for (double k : {3.0, 2.0}) {
    INFO("k = " << k);
    const auto ps = tolerance_parameters(d, Distribution{DistributionKind::normal, k});
    REQUIRE(ps.size() == 7);
    const long long n = 200000;
    std::vector<double> s1(ps.size()), s2(ps.size()), s4(ps.size());
    for (long long t = 0; t < n; ++t) {
      const auto x = tolerance_deviations(ps, 7, t);
      for (std::size_t i = 0; i < x.size(); ++i) {
        s1[i] += x[i];
        s2[i] += x[i] * x[i];
        s4[i] += x[i] * x[i] * x[i] * x[i];
      }
    }
    for (std::size_t i = 0; i < ps.size(); ++i) {
      INFO(ps[i].name);
      const double mean = s1[i] / n, var = s2[i] / n - mean * mean;
      // Sampling errors at n = 2e5: mean 2.2e-3 / k (one standard error), sigma 0.16 %, kurtosis
      // about 0.01. The mean gets 5 standard errors: 7 quantities at 1.8 failed one seed in five.
      CHECK(std::fabs(mean) < 5.0 / (k * std::sqrt(static_cast<double>(n))));
      CHECK(std::sqrt(var) == Approx(1.0 / k).epsilon(0.01));
      CHECK(s4[i] / n / (var * var) == Approx(3.0).epsilon(0.03));  // uniform would give 1.8
      CHECK(deviation_sigma(ps[i].distribution) == 1.0 / k);
    }
  }
  // The run itself: without REXT the sensitivity is S0 alone and the null is VNULL0 alone, so
  // their spreads are S0 * 10 % / 3 and 0.3 V / 3.
  ToleranceOptions o;
  o.trials = 200000;
  o.distribution = Distribution{DistributionKind::normal, 3.0};
  const ToleranceResult r = run_tolerance(d, o);
  CHECK(r.distribution == TrialDistribution::normal);
  CHECK(r.figures[0].std == Approx(12.5 * 0.10 / 3.0).epsilon(0.01));
  CHECK(r.figures[1].std == Approx(0.3 / 3.0).epsilon(0.01));
  // The tails pass the tolerance: about 0.27 % of the trials lie beyond 3 sigma.
  CHECK(r.figures[1].max > 2.8);
  CHECK(r.figures[1].min < 2.2);
  // Uniform within the tolerance, for comparison: sigma = 0.3 V / sqrt(3), never past it.
  o.distribution = Distribution{};
  const ToleranceResult u = run_tolerance(d, o);
  CHECK(u.distribution == TrialDistribution::uniform);
  CHECK(u.figures[1].std == Approx(0.3 / std::sqrt(3.0)).epsilon(0.01));
  CHECK(u.figures[1].max <= 2.8);
}

TEST_CASE("tolerance: the design's distributions, per quantity and with \"*\"", "[tolerance]") {
  const std::string head = R"({"part": "adxrs150", "external": {"cmid": "100n", "cout": "22n"})";
  const Design plain = parse(head + "}");
  const Design mixed = parse(head + R"(, "distributions": {"cout": "normal", "S0": {"type": "normal", "k": 2}}})");
  CHECK(parameter_distribution(mixed, "COUT").kind == DistributionKind::normal);
  CHECK(parameter_distribution(mixed, "COUT").k_sigma == 3.0);
  CHECK(parameter_distribution(mixed, "S0").k_sigma == 2.0);
  CHECK(parameter_distribution(mixed, "VNULL0").kind == DistributionKind::uniform);
  const Design star = parse(head + R"(, "distributions": {"*": "normal", "VNULL0": "uniform"}})");
  CHECK(parameter_distribution(star, "RSEN1").kind == DistributionKind::normal);
  CHECK(parameter_distribution(star, "VNULL0").kind == DistributionKind::uniform);
  ToleranceOptions o;
  o.trials = 20000;
  const ToleranceResult a = run_tolerance(plain, o), b = run_tolerance(mixed, o);
  CHECK(b.distribution == TrialDistribution::mixed);
  // A uniform quantity keeps its draws when another turns normal: VNULL0 alone sets the null.
  CHECK(a.figures[1].mean == b.figures[1].mean);
  CHECK(a.figures[1].std == b.figures[1].std);
  // S0 at k = 2: sigma = 10 % / 2.
  CHECK(b.figures[0].std == Approx(12.5 * 0.05).epsilon(0.03));
  // The run's own --dist replaces the file's laws.
  o.distribution = Distribution{};
  CHECK(run_tolerance(mixed, o).figures[0].std == a.figures[0].std);
  o.distribution = Distribution{DistributionKind::normal, 0.0};
  CHECK_THROWS_WITH(run_tolerance(mixed, o), "k_sigma: must be in (0, 100], got 0");
}

TEST_CASE("tolerance: each part's contribution to the spread (Eq. 7.17)", "[tolerance]") {
  // ADXRS150 with REXT 330k +/-1 %: S = S0 REXT / (ROUT + REXT), so ROUT moves the sensitivity.
  const Design d = parse(R"({"part": "adxrs150", "external": {"cmid": "100n", "cout": "22n",
                             "rext": {"value": "330k", "tolerance_percent": 1}}})");
  ToleranceOptions o;
  o.trials = 100000;
  const ToleranceResult r = run_tolerance(d, o);
  REQUIRE(r.contributions.size() == r.parameters.size());
  auto find = [&r](const std::string& name) {
    for (const auto& c : r.contributions)
      if (c.parameter == name) return c;
    FAIL("no contribution for " << name);
    return ToleranceContribution{};
  };
  // s0 in mV/(deg/s), the unit of the sensitivity figure.
  const double s0 = 12.5, rout = 180e3, rext = 330e3, h = 0.01, s = 1.0 / std::sqrt(3.0);
  const double sens = s0 * rext / (rout + rext), kk = rext / (rout + rext);
  // ROUT alone: the secant over +/- s of Eq. 7.17, exactly, and the analytic dS/dROUT * sigma.
  const double secant = s0 * rext / 2.0 * (1.0 / (rout * (1 + s * h) + rext) - 1.0 / (rout * (1 - s * h) + rext));
  const double analytic = -s0 * rext * rout * h * s / ((rout + rext) * (rout + rext));
  CHECK(find("ROUT").sigma[0] == Approx(secant).epsilon(1e-9));
  CHECK(find("ROUT").sigma[0] == Approx(analytic).epsilon(1e-4));
  // S0 is linear in S: S * 10 % / sqrt(3); VNULL0 is linear in the null: 0.3 V * k / sqrt(3).
  CHECK(find("S0").sigma[0] == Approx(sens * 0.10 * s).epsilon(1e-12));
  CHECK(find("VNULL0").sigma[1] == Approx(0.3 * kk * s).epsilon(1e-12));
  // RSEN and CMID do not reach the sensitivity (the part's trim, Eq. 7.12).
  CHECK(find("RSEN1").sigma[0] == 0.0);
  CHECK(find("CMID").share_percent[0] == 0.0);
  // Shares add up to 100 % and the linear std matches the trials' where the figure is near-linear.
  for (std::size_t f = 0; f < 3; ++f) {
    double total = 0.0;
    for (const auto& c : r.contributions) total += c.share_percent[f];
    CHECK(total == Approx(100.0).epsilon(1e-9));
    // The bandwidth is not linear in COUT over +/-10 % (1/C): a looser check there.
    CHECK(r.linear_std[f] == Approx(r.figures[f].std).epsilon(f < 2 ? 0.02 : 0.1));
  }
  CHECK(find("S0").share_percent[0] > 99.0);
  // The largest share per figure: S0 for the sensitivity, COUT for the bandwidth, VNULL0 for the null.
  CHECK(largest_contribution(r, ToleranceFigure::sensitivity).parameter == "S0");
  CHECK(largest_contribution(r, ToleranceFigure::bandwidth).parameter == "COUT");
  CHECK(largest_contribution(r, ToleranceFigure::null).parameter == "VNULL0");
  for (std::size_t f = 0; f < tolerance_figure_count; ++f)
    for (const auto& c : r.contributions)
      CHECK(c.share_percent[f] <= largest_contribution(r, static_cast<ToleranceFigure>(f)).share_percent[f]);
  CHECK_THROWS_AS(largest_contribution(ToleranceResult{}, ToleranceFigure::null), InputError);
  // Normal, tolerance = 3 sigma: S0 contributes S * 10 % / 3.
  o.distribution = Distribution{DistributionKind::normal, 3.0};
  o.trials = 100;
  const ToleranceResult n = run_tolerance(d, o);
  CHECK(n.contributions[0].parameter == "S0");
  CHECK(n.contributions[0].sigma[0] == Approx(sens * 0.10 / 3.0).epsilon(1e-12));
  // The netlist path gives the same contributions.
  o.force_netlist = true;
  const ToleranceResult m = run_tolerance(d, o);
  for (std::size_t i = 0; i < n.contributions.size(); ++i)
    for (std::size_t f = 0; f < 4; ++f)
      CHECK(m.contributions[i].sigma[f] ==
            Approx(n.contributions[i].sigma[f]).epsilon(1e-6).margin(1e-9 * std::fabs(n.figures[f].nominal)));
}

TEST_CASE("tolerance: the null trimmed per board (Eq. 7.18)", "[tolerance]") {
  const Design d = load("adxrs150.json");
  ToleranceOptions o;
  o.trials = 2000;
  o.keep_values = true;
  o.trim_null = true;
  const double vref = 2.5, vs = 5.0, rout = 180e3;
  for (const std::optional<ESeries> series : {std::optional<ESeries>{}, std::optional<ESeries>{ESeries::e96}}) {
    o.trim_series = series;
    const ToleranceResult r = run_tolerance(d, o);
    REQUIRE(r.trim_target_null_v);
    CHECK(*r.trim_target_null_v == 2.5);
    CHECK(r.trim_series == series);
    CHECK(std::string(trim_series_name(r.trim_series)) == (series ? "E96" : "exact"));
    std::size_t iv = 99, ir = 99, in = 99;
    for (std::size_t i = 0; i < r.parameters.size(); ++i) {
      if (r.parameters[i].name == "VNULL0") iv = i;
      if (r.parameters[i].name == "ROUT") ir = i;
      if (r.parameters[i].name == "RNULL") in = i;
    }
    REQUIRE(in == r.parameters.size() - 1);
    CHECK(r.parameters[in].half_width == 0.01);
    // Each trial by hand: the board's null V0, the RNULL of Eq. 7.6 for 2.5 V - V0 with the nominal
    // ROUT (snapped), that part at its own +/-1 %, and the null it gives with the board's ROUT.
    for (long long t = 0; t < o.trials; ++t) {
      const auto x = tolerance_deviations(r.parameters, o.seed, t);
      const double v0 = 2.5 + 0.3 * x[iv], rout_t = rout * (1 + 0.01 * x[ir]), delta = 2.5 - v0;
      double expected = v0;
      if (std::fabs(delta) >= 1e-6) {
        double rn = delta > 0 ? vref * rout / delta : (vs - vref) * rout / -delta;
        if (series) rn = eseries_nearest(rn, *series);
        rn *= 1 + 0.01 * x[in];
        expected += delta > 0 ? vref * rout_t / rn : -(vs - vref) * rout_t / rn;
      }
      INFO("trial " << t);
      REQUIRE(r.values[1][static_cast<std::size_t>(t)] == Approx(expected).epsilon(1e-12));
    }
    // The residual is the trim's: RNULL's and ROUT's 1 % (and the E96 step) of a shift of at most
    // 0.3 V, against 0.3 V / sqrt(3) untrimmed.
    CHECK(r.figures[1].std < (series ? 6e-3 : 3e-3));
    CHECK(r.figures[1].worst_high - 2.5 < (series ? 0.011 : 0.0061));
    // The netlist path trims the same way.
    ToleranceOptions n = o;
    n.force_netlist = true;
    n.trials = 200;
    const ToleranceResult m = run_tolerance(d, n);
    for (std::size_t t = 0; t < 200; ++t) CHECK(m.values[1][t] == Approx(r.values[1][t]).epsilon(1e-9));
  }
  // Without the trim the null spreads over V_NULL0's 0.3 V.
  o.trim_null = false;
  CHECK(run_tolerance(d, o).figures[1].std > 0.15);
}

TEST_CASE("a trial's bandwidth on a Sallen-Key cascade is the direct search's to 2e-10 (Eq. 7.15)", "[tolerance]") {
  // On the 4th-order design the modal sum misses the direct solve by about 1e-10 of the DC gain
  // (near poles whose residues cancel). Where it passes its 1e-10 check the trial keeps it (within
  // ~1e-10); where it fails, the crossing it finds is refined by secant steps on the direct solve
  // (measured: within 1e-15 of Transfer). Each toleranced element at +1 (its value x (1 + tol)),
  // against a design file with that value, analysed by Transfer.
  const std::string path = gyrochain::test::source_path("tests/data/adxrs150_fourth_order.json");
  const Design d = load_design(path);
  const Chain chain = make_chain(d);
  const std::vector<ToleranceParameter> ps = tolerance_parameters(d);
  int checked = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    std::string name = ps[i].name;
    if (ps[i].absolute || name == "S0" || name.rfind("RSEN", 0) == 0 || name == "ROUT") continue;  // the part's own
    if (name == "CMID" || name == "COUT" || name == "REXT" || name == "RNULL")
      std::transform(name.begin(), name.end(), name.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    std::vector<double> x(ps.size(), 0.0);
    x[i] = 1.0;
    const double bw = tolerance_figures(chain, x, true)[tolerance_figure_index("bandwidth_hz")];
    const double value = ps[i].nominal * (1.0 + ps[i].half_width);
    const Design di = load_design_with(path, {{name, fmt::format("{:.17g}", value)}});
    const double direct = Transfer(chain_state_space(di), 0).bandwidth_hz();
    INFO(ps[i].name << " = " << value << ": relative difference " << bw / direct - 1.0);
    CHECK(std::fabs(bw / direct - 1.0) < 2e-10);
    ++checked;
  }
  CHECK(checked >= 15);
}

// ToleranceOptions::stop_after_failures (a yield decided early, Eq. 9.33): the run stops exactly
// when the whole run has more trials that miss a spec than the limit, on 1 or 2 threads and over
// several blocks, on the closed form and the netlist path; a run that does not stop is the plain run.
TEST_CASE("tolerance: a run stops once more trials miss a spec than allowed, and only then", "[tolerance]") {
  for (const char* name : {"adxrs150.json", "adxrs150_adc.json"}) {
    INFO(name);
    const Chain chain = make_chain(load(name));
    ToleranceOptions o;
    o.trials = name == std::string("adxrs150.json") ? 40000 : 9000;  // 5 and 2 blocks
    o.seed = 7;
    const double s0 = run_tolerance(chain, o).figures[0].nominal;
    o.specs = {{0, s0 * 0.97, s0 * 1.03}};
    const ToleranceResult plain = run_tolerance(chain, o);
    REQUIRE(plain.yield_percent);
    const long long failures = o.trials - std::llround(*plain.yield_percent * static_cast<double>(o.trials) / 100.0);
    INFO(failures);
    REQUIRE(failures > 10);
    REQUIRE(failures < o.trials);
    for (const unsigned threads : {1u, 2u}) {
      INFO(threads);
      o.threads = threads;
      o.stop_after_failures = failures - 1;
      CHECK(run_tolerance(chain, o).stopped);
      o.stop_after_failures = failures;
      const ToleranceResult full = run_tolerance(chain, o);
      CHECK_FALSE(full.stopped);
      check_same(full, plain);
      o.stop_after_failures = -1;
    }
  }
}
