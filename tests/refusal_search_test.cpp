// Tests of the refusals' searches (src/refusal_search.hpp, docs/theory.md Eq. 9.30, 9.32): the
// yield search's screen.
#include <catch2/catch.hpp>

#include <optional>
#include <vector>

#include "gyrochain/requirements.hpp"
#include "refusal_search.hpp"

using namespace gyrochain;

TEST_CASE("a screened yield is within reach of the target when its Wilson upper bound reaches it (Eq. 9.32)",
          "[refusal_search]") {
  // n = 1000, z = 3.09: 95 % gives an upper bound of 96.7 %, 98.5 % gives 99.3 %.
  CHECK_FALSE(detail::yield_within_reach(95.0, 1000, 99.0));
  CHECK(detail::yield_within_reach(98.5, 1000, 99.0));
  CHECK(detail::yield_within_reach(99.5, 1000, 99.0));
  CHECK(detail::yield_within_reach(0.0, 1000, 0.5));  // 0 of 1000: the bound is 0.95 %
  CHECK_FALSE(detail::yield_within_reach(0.0, 1000, 1.0));
}

TEST_CASE("the yield search runs a tolerance step at full trials only when its screen is within reach (Eq. 9.32)",
          "[refusal_search]") {
  Requirements req;
  req.yield_target_percent = 99.0;
  req.yield_trials = 10000;
  req.capacitor_tolerance = 0.05;
  req.resistor_tolerance = 0.01;
  std::vector<long long> trials;
  SECTION("no step within reach: every step screened, none run in full") {
    const auto named = detail::nearest_yield_change(req, [&](const Requirements& r) -> std::optional<double> {
      trials.push_back(r.yield_trials);
      return 90.0;
    });
    CHECK_FALSE(named);
    CHECK(trials == std::vector<long long>{1000, 1000, 1000, 1000});  // C 2 %, C 1 %, R 0.5 %, R 0.1 %
  }
  SECTION("the step that reaches the target is run in full and named with its full yield") {
    const auto named = detail::nearest_yield_change(req, [&](const Requirements& r) -> std::optional<double> {
      trials.push_back(r.yield_trials);
      if (r.resistor_tolerance < 0.002) return r.yield_trials == 1000 ? 99.1 : 99.4;
      return r.capacitor_tolerance < 0.015 ? 98.6 : 80.0;  // C 1 %: within reach, then short in full
    });
    REQUIRE(named);
    CHECK(*named == "resistors at 0.1 % give a yield of 99.4 %");
    CHECK(trials == std::vector<long long>{1000, 1000, 10000, 1000, 1000, 10000});
  }
  SECTION("a search at no more trials than the screen runs each step once") {
    req.yield_trials = 500;
    (void)detail::nearest_yield_change(req, [&](const Requirements& r) -> std::optional<double> {
      trials.push_back(r.yield_trials);
      return 90.0;
    });
    CHECK(trials == std::vector<long long>{500, 500, 500, 500});
  }
}
