// Tests of the rate profiles: rate(t) of each kind, schedules and their reading windows, errors.
#include <catch2/catch.hpp>

#include <cmath>

#include "gyrochain/error.hpp"
#include "gyrochain/profile.hpp"
#include "gyrochain/units.hpp"
#include "test_util.hpp"

using namespace gyrochain;
using gyrochain::test::source_path;

TEST_CASE("rate(t) of each profile kind", "[profile]") {
  const Profile c = parse_profile(R"({"type": "constant", "rate_dps": 12.5, "duration_s": 2})", "c.json");
  CHECK(c.rate(0.0) == 12.5);
  CHECK(c.rate(1.5) == 12.5);
  CHECK(c.name == "c");
  const Profile s = parse_profile(R"({"type": "step", "rate_dps": 100, "initial_rate_dps": -10, "step_time_s": 0.5, "duration_s": 1})", "s");
  CHECK(s.rate(0.5) == -10.0);
  CHECK(s.rate(0.5000001) == 100.0);
  CHECK(step_profile(30.0, 1.0).rate(0.0) == 0.0);
  CHECK(step_profile(30.0, 1.0).rate(1e-9) == 30.0);
  const Profile r = parse_profile(R"({"type": "ramp", "ramp_dps_per_s": 10, "initial_rate_dps": 5, "start_s": 1, "duration_s": 5})", "r");
  CHECK(r.rate(0.5) == 5.0);
  CHECK(r.rate(3.0) == Approx(25.0));
  const Profile sn = parse_profile(R"({"type": "sine", "amplitude_dps": 2, "frequency_hz": "1k", "offset_dps": 1, "phase_deg": 90, "duration_s": 1})", "sn");
  CHECK(sn.rate(0.0) == Approx(3.0));
  CHECK(sn.rate(0.25e-3) == Approx(1.0).margin(1e-12));
  const Profile ch = parse_profile(R"({"type": "chirp", "amplitude_dps": 1, "start_hz": 1, "stop_hz": 11, "duration_s": 10})", "ch");
  // Linear chirp: phase 2 pi (f0 t + (f1 - f0) t^2 / (2 T)); at t = 1: 2 pi 1.5.
  CHECK(ch.rate(1.0) == Approx(std::sin(two_pi * 1.5)).margin(1e-12));
  const Profile lc = parse_profile(R"({"type": "chirp", "amplitude_dps": 1, "start_hz": 1, "stop_hz": 100, "sweep": "log", "duration_s": 2})", "lc");
  // Log chirp: phase 2 pi f0 T (k^(t/T) - 1)/ln k with k = 100: at t = 1, 2 pi 2 (10 - 1)/ln 100.
  CHECK(lc.rate(1.0) == Approx(std::sin(two_pi * 2.0 * 9.0 / std::log(100.0))).margin(1e-9));
  CHECK(lc.rate(0.0) == Approx(0.0).margin(1e-12));
  const Profile sg = parse_profile(R"({"type": "segments", "segments": [
      {"duration_s": 1, "rate_dps": 10}, {"duration_s": 2, "end_rate_dps": 30}, {"duration_s": 1, "start_rate_dps": 0, "end_rate_dps": -4}]})", "sg");
  CHECK(sg.duration_s == 4.0);
  CHECK(sg.rate(0.5) == 10.0);
  CHECK(sg.rate(2.0) == Approx(20.0));
  CHECK(sg.rate(3.5) == Approx(-2.0));
  CHECK(sg.rate(10.0) == -4.0);
}

TEST_CASE("schedule: plateaus, duration and reading windows", "[profile]") {
  const Profile p = load_profile(source_path("designs/profiles/paper_table1.json"));
  CHECK(p.kind == ProfileKind::schedule);
  REQUIRE(p.plateaus.size() == 5);
  const double rates[] = {135, 120, 100, 90, 60};
  for (std::size_t i = 0; i < 5; ++i) {
    CHECK(p.plateaus[i].rate_dps == rates[i]);
    CHECK(p.plateaus[i].readings == 10);
    CHECK(p.plateaus[i].interval_s == 30.0);
  }
  CHECK(p.duration_s == Approx(5 * (10 + 300)));
  const auto w = p.reading_windows();
  REQUIRE(w.size() == 50);
  CHECK(w[0].group == 1);
  CHECK(w[0].start_s == 10.0);
  CHECK(w[1].start_s - w[0].start_s == 30.0);
  CHECK(w[10].group == 2);
  CHECK(w[10].start_s == 320.0);
  CHECK(p.rate(309.9) == 135.0);
  CHECK(p.rate(310.0) == 120.0);

  const Profile ieee = load_profile(source_path("designs/profiles/ieee_scale_factor.json"));
  std::vector<double> got;
  for (const Plateau& q : ieee.plateaus) got.push_back(q.rate_dps);
  for (const double r : {30.0, 60.0, 90.0, 120.0, 150.0}) {
    CHECK(std::count(got.begin(), got.end(), r) == 1);
    CHECK(std::count(got.begin(), got.end(), -r) == 1);
  }
  CHECK(std::count(got.begin(), got.end(), 0.0) >= 1);

  const Profile t = parse_profile(R"({"type": "schedule", "readings": 3, "interval_s": 2, "window_s": 0.5, "settle_s": 1,
      "plateaus": [{"rate_dps": 1}, {"rate_dps": 2, "readings": 1, "window_s": 2}], "temperature": {"start_c": 20, "end_c": 30}})", "t");
  CHECK(t.duration_s == Approx(7 + 3));
  CHECK(t.reading_windows().size() == 4);
  CHECK(t.reading_windows()[3].window_s == 2.0);
  CHECK(t.temperature_c(5.0) == Approx(25.0));
}

TEST_CASE("bad profiles give clear errors", "[profile]") {
  auto msg = [](const std::string& text) {
    try {
      (void)parse_profile(text, "p.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(msg(R"({"type": "warp", "duration_s": 1})"), Catch::Contains("p.json: /type: unknown profile type \"warp\""));
  CHECK_THAT(msg(R"({"type": "constant", "rate_dps": 1, "duration_s": 1, "rate": 2})"), Catch::Contains("/rate: unknown key"));
  CHECK_THAT(msg(R"({"type": "constant", "rate_dps": 1, "duration_s": -1})"), Catch::Contains("/duration_s"));
  CHECK_THAT(msg(R"({"type": "schedule", "plateaus": []})"), Catch::Contains("at least one plateau"));
  CHECK_THAT(msg(R"({"type": "schedule", "plateaus": [{"rate_dps": 1, "interval_s": 1, "window_s": 2}]})"),
             Catch::Contains("/plateaus/0/window_s: the averaging window"));
  CHECK_THAT(msg(R"({"type": "schedule", "plateaus": [{"rate_dps": 1, "readings": 0}]})"), Catch::Contains("/plateaus/0/readings"));
  CHECK_THAT(msg(R"({"type": "segments", "segments": [{"duration_s": 1}]})"), Catch::Contains("/segments/0"));
  CHECK_THAT(msg(R"({"type": "chirp", "amplitude_dps": 1, "start_hz": 1, "stop_hz": 2, "sweep": "cubic", "duration_s": 1})"),
             Catch::Contains("/sweep"));
  CHECK_THAT(msg("{\"type\": \"constant\""), Catch::Contains("p.json"));
  CHECK_THROWS_AS(constant_profile(1.0, 0.0), InputError);
  CHECK_THROWS_AS(sine_profile(1.0, -1.0, 1.0), InputError);
  CHECK_THROWS_AS(ramp_profile(1e6, 10.0), InputError);
}
