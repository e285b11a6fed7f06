// Tests of the chain's range (docs/theory.md Eq. 8.1-8.2) against hand values.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "gyrochain/chain_range.hpp"
#include "gyrochain/closed_form.hpp"
#include "gyrochain/design.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/transfer.hpp"
#include "test_util.hpp"
#include "design_shortcuts.hpp"

using namespace gyrochain;
using gyrochain::test::source_path;

namespace {

// The shipped ADC chain (RC, UBUF of A0 = 1e5, 2/3 divider) with the ADC at `output`.
Design adc_chain(const std::string& output, const std::string& ubuf_swing = "") {
  const std::string text = R"({"part": "adxrs150", "external": {"cmid": "100n", "cout": "22n"},
    "stages": [
      {"type": "resistor",  "name": "RAA",   "nodes": ["rateout", "aa"], "value": "10k"},
      {"type": "capacitor", "name": "CAA",   "nodes": ["aa", "gnd"],     "value": "47n"},
      {"type": "opamp",     "name": "UBUF",  "in_p": "aa", "in_n": "buf", "out": "buf", "gain": 1e5, "gbw_hz": "1Meg")" +
                           ubuf_swing + R"(},
      {"type": "resistor",  "name": "RDIV1", "nodes": ["buf", "adc"],    "value": "10k"},
      {"type": "resistor",  "name": "RDIV2", "nodes": ["adc", "gnd"],    "value": "20k"}],
    "output": ")" + output + R"(",
    "simulation": {"adc": {"bits": 12, "min_v": 0, "max_v": 3.3, "sample_rate_hz": 1000}}})";
  return parse_design(text, source_path("designs/inline.json"));
}

constexpr double a0 = 1e5 / (1e5 + 1.0);  // the buffer's closed-loop gain A0/(1 + A0)

}  // namespace

TEST_CASE("node_rate_span: Eq. 8.1 for rising, falling and flat nodes", "[chain_range]") {
  const RateSpan up = node_rate_span(2.5, 0.0125, 0.25, 4.75);
  CHECK(up.min_dps == Approx(-180.0).epsilon(1e-14));
  CHECK(up.max_dps == Approx(180.0).epsilon(1e-14));
  const RateSpan down = node_rate_span(1.0, -0.01, 0.0, 3.0);  // ends swap for a negative gain
  CHECK(down.min_dps == Approx(-200.0).epsilon(1e-14));
  CHECK(down.max_dps == Approx(100.0).epsilon(1e-14));
  const RateSpan flat = node_rate_span(1.0, 0.0, 0.0, 3.0);
  CHECK(std::isinf(flat.min_dps));
  CHECK(flat.min_dps < 0.0);
  CHECK(std::isinf(flat.max_dps));
  const RateSpan none = node_rate_span(4.0, 0.0, 0.0, 3.0);
  CHECK(none.min_dps > none.max_dps);
}

TEST_CASE("without stages or ADC the chain's range is Eq. 1.9 at RATEOUT", "[chain_range]") {
  for (const char* f : {"designs/adxrs150.json", "designs/adxrs150_asymmetric.json", "designs/adxrs300.json"}) {
    const Design d = load_design(source_path(f));
    const ChainRange r = chain_range(d);
    const ChainSummary s = summarize(d);
    const RateRange cf = rate_range(closed_form(d).null_v, closed_form(d).sensitivity_v_per_dps, d.part.output_min_v,
                                    d.part.output_max_v);
    CHECK(r.min_dps == Approx(cf.min_dps).epsilon(1e-9));
    CHECK(r.max_dps == Approx(cf.max_dps).epsilon(1e-9));
    CHECK(s.range_min_dps == r.min_dps);
    CHECK(r.limit_min.key == "part.output_min_v");
    CHECK(r.limit_max.key == "part.output_max_v");
    CHECK(r.limit_min.node == "rateout");
    CHECK(r.nodes.size() == 1);
  }
}

TEST_CASE("a buffer driving a 0-3.3 V ADC directly: the ADC sets the top, RATEOUT the bottom", "[chain_range]") {
  const Design d = adc_chain("buf");
  const ChainRange r = chain_range(d);
  // Hand values: the RC passes DC; the buffer gives A0/(1+A0) of RATEOUT's 2.5 V + 12.5 mV/(deg/s).
  CHECK(r.max_dps == Approx((3.3 - 2.5 * a0) / (0.0125 * a0)).epsilon(1e-9));  // 64.0 deg/s
  CHECK(r.min_dps == Approx(-180.0).epsilon(1e-9));
  CHECK(r.limit_max.node == "buf");
  CHECK(r.limit_max.key == "simulation.adc.max_v");
  CHECK(r.limit_max.kind == LimitKind::adc_input_span);
  CHECK(r.limit_min.node == "rateout");
  CHECK(r.limit_min.key == "part.output_min_v");
  CHECK(r.output_node == "buf");
  const ChainSummary s = summarize(d);
  CHECK(s.range_max_dps == r.max_dps);
  CHECK(s.range.limit_max.node == "buf");
}

TEST_CASE("the shipped ADC design: the divider keeps the ADC inside RATEOUT's range", "[chain_range]") {
  const ChainRange r = chain_range(load_design(source_path("designs/adxrs150_adc.json")));
  CHECK(r.min_dps == Approx(-180.0).epsilon(1e-9));
  CHECK(r.max_dps == Approx(180.0).epsilon(1e-9));  // the ADC top is (3.3 - 5/3 a0)/(0.0125 * 2/3 a0) = 196 deg/s
  CHECK(r.limit_max.key == "part.output_max_v");
  REQUIRE(r.nodes.size() == 2);
  CHECK(r.nodes[1].node == "adc");
  CHECK(r.nodes[1].max_dps == Approx((3.3 - 2.5 * a0 * 2.0 / 3.0) / (0.0125 * a0 * 2.0 / 3.0)).epsilon(1e-9));
  CHECK(r.nodes[1].min_dps == Approx(-200.0).epsilon(1e-9));
}

TEST_CASE("an op-amp stage's swing limits the range at its output", "[chain_range]") {
  const Design d = adc_chain("adc", R"(, "swing_min_v": 0.1, "swing_max_v": 3.0)");
  REQUIRE(d.stages[2].swing_max_v.has_value());
  CHECK(*d.stages[2].swing_max_v == 3.0);
  const ChainRange r = chain_range(d);
  CHECK(r.max_dps == Approx((3.0 - 2.5 * a0) / (0.0125 * a0)).epsilon(1e-9));  // 40 deg/s
  CHECK(r.limit_max.node == "buf");
  CHECK(r.limit_max.key == "stages.UBUF.swing_max_v");
  CHECK(r.limit_max.kind == LimitKind::opamp_swing);
  CHECK(r.limit_max.stage == "UBUF");
  CHECK(limit_name(r.limit_max) == "UBUF swing");
  CHECK(r.min_dps == Approx(-180.0).epsilon(1e-9));  // UBUF's 0.1 V is at -192 deg/s
  // Only one side given: the other side is free.
  const ChainRange one = chain_range(adc_chain("adc", R"(, "swing_max_v": 3.0)"));
  CHECK(one.max_dps == Approx(r.max_dps).epsilon(1e-12));
  CHECK(one.limit_min.key == "part.output_min_v");
}

TEST_CASE("an inverting stage swaps which limit sets which side", "[chain_range]") {
  const std::string text = R"({"part": "adxrs150", "external": {"cmid": "100n", "cout": "22n"},
    "stages": [{"type": "vcvs", "name": "EINV", "nodes": ["inv", "gnd"], "control": ["rateout", "gnd"], "gain": -2},
               {"type": "resistor", "name": "RL", "nodes": ["inv", "gnd"], "value": "10k"}],
    "output": "inv",
    "simulation": {"adc": {"bits": 12, "min_v": -6, "max_v": -1, "sample_rate_hz": 1000}}})";
  const ChainRange r = chain_range(parse_design(text, source_path("designs/inline.json")));
  // inv = -5 V - 0.025 V/(deg/s): -1 V at -160 deg/s, -6 V at +40 deg/s.
  CHECK(r.min_dps == Approx(-160.0).epsilon(1e-9));
  CHECK(r.limit_min.key == "simulation.adc.max_v");
  CHECK(r.max_dps == Approx(40.0).epsilon(1e-9));
  CHECK(r.limit_max.key == "simulation.adc.min_v");
  CHECK(r.warnings.empty());
}

TEST_CASE("a null outside a node's limits warns that there is no range", "[chain_range]") {
  const std::string text = R"({"part": "adxrs150", "external": {"cmid": "100n", "cout": "22n"},
    "simulation": {"adc": {"bits": 12, "min_v": 0, "max_v": 2, "sample_rate_hz": 1000}}})";
  const Design d = parse_design(text, source_path("designs/inline.json"));
  const ChainRange r = chain_range(d);
  CHECK(r.max_dps == Approx(-40.0).epsilon(1e-9));  // zero rate is outside the range
  REQUIRE(r.warnings.size() == 1);
  CHECK(r.warnings[0] == "null at node rateout (2.5 V) is beyond its ADC input span limit simulation.adc.max_v = 2 V: no rate range");
  const ChainSummary s = summarize(d);
  CHECK(std::find(s.warnings.begin(), s.warnings.end(), r.warnings[0]) != s.warnings.end());
}

TEST_CASE("op-amp swing keys: both optional, ordered", "[chain_range][design]") {
  CHECK_FALSE(adc_chain("adc").stages[2].swing_min_v.has_value());
  CHECK_THROWS_WITH(adc_chain("adc", R"(, "swing_min_v": 3, "swing_max_v": 3)"),
                    Catch::Contains("/stages/2/swing_max_v: must be above swing_min_v (3 V), got 3 V"));
  CHECK_THROWS_WITH(adc_chain("adc", R"(, "swing_max_v": "3k")"), Catch::Contains("/stages/2/swing_max_v"));
}

TEST_CASE("limit_name spells each limit kind as info and the range warnings print it", "[chain_range]") {
  CHECK(limit_name({"rateout", LimitKind::rateout_swing, "", "part.output_max_v", 4.75, true}) == "RATEOUT swing");
  CHECK(limit_name({"buf", LimitKind::opamp_swing, "UBUF", "stages.UBUF.swing_max_v", 3.0, true}) == "UBUF swing");
  CHECK(limit_name({"p", LimitKind::opamp_input_common_mode, "UBUF", "stages.UBUF.cm_max_v", 3.0, true}) ==
        "UBUF input common mode");
  CHECK(limit_name({"adc", LimitKind::adc_input_span, "", "simulation.adc.max_v", 3.3, true}) == "ADC input span");
  CHECK(limit_name(NodeLimit{}).empty());
  // node_limits names the stage of each op-amp limit.
  const Design d = adc_chain("adc", R"(, "swing_min_v": 0.1, "swing_max_v": 3.0)");
  std::size_t opamp_limits = 0;
  for (const NodeLimit& l : node_limits(d)) {
    if (l.key.rfind("stages.", 0) != 0) continue;
    ++opamp_limits;
    CHECK(l.kind == LimitKind::opamp_swing);
    CHECK(l.stage == "UBUF");
  }
  CHECK(opamp_limits == 2);
}
