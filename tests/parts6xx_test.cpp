// Tests of the ADXRS6xx parts (issue 15): no CMID pin, the internal pole, ratiometric output,
// rated range beside swing range, self-test and TEMP. Each datasheet example cites its page;
// the figures are in docs/sources/adxrs6xx-figures.md.
#include <catch2/catch.hpp>

#include "gyrochain/chain_range.hpp"
#include "gyrochain/closed_form.hpp"
#include "gyrochain/design.hpp"
#include "gyrochain/designer.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/netlist.hpp"
#include "gyrochain/tolerance.hpp"
#include "gyrochain/transfer.hpp"
#include "test_util.hpp"
#include "design_shortcuts.hpp"

using namespace gyrochain;
using gyrochain::test::source_path;

namespace {

Design parse(const std::string& text) { return parse_design(text, source_path("designs/inline.json")); }

}  // namespace

TEST_CASE("ADXRS652 with REXT = 1.07 MOhm gives 5.99 mV/(deg/s) [DS652 p.9]", "[parts6xx]") {
  const Design d = load_design(source_path("designs/adxrs652_range.json"));
  const ClosedForm f = closed_form(d);
  // 7.0 mV/(deg/s) x (180k || 1.07M)/180k = 7.0 x 1.07/1.25 (Eqs. 1.2, 1.3).
  CHECK(f.sensitivity_v_per_dps * 1e3 == Approx(7.0 * 1.07 / 1.25).epsilon(1e-12));
  CHECK(f.sensitivity_v_per_dps * 1e3 == Approx(5.99).margin(0.005));
  const ChainSummary s = summarize(d);  // the netlist agrees
  CHECK(s.sensitivity_v_per_dps == Approx(f.sensitivity_v_per_dps).epsilon(1e-9));
  // No other change: the null stays at VRATIO/2 (the SUMJ reference is taken at the null, Eq. 1.12).
  CHECK(s.null_v == Approx(2.5).epsilon(1e-9));
}

TEST_CASE("ADXRS642 with REXT = 225 kOhm is rated about +/-450 deg/s from +/-250 [DS642 p.10]", "[parts6xx]") {
  const Design d = load_design(source_path("designs/adxrs642_range.json"));
  CHECK(d.part.range_dps == 250.0);
  const ChainSummary s = summarize(d);
  const RatedRange r = rated_range(d, s.range);
  CHECK(r.multiplier == Approx(1.8).epsilon(1e-12));  // ROUT' = 100 kOhm
  CHECK(r.rated_dps == Approx(450.0).epsilon(1e-12));
  // COUT 18 nF keeps f_OUT = 88.4 Hz at ROUT' = 100 kOhm (Eq. 1.6).
  CHECK(s.f_out_hz == Approx(1.0 / (two_pi * 100e3 * 18e-9)).epsilon(1e-9));
  // Its swing (+/-578.6 deg/s) passes the 450 deg/s limit, its usable range does not: the warning
  // names the swing, so that it does not contradict "usable +/-450" above it.
  CHECK(std::max(-s.range_min_dps, s.range_max_dps) > d.part.rate_limit_dps);
  int past_limit = 0;
  for (const std::string& w : s.warnings)
    if (w.find("linear limit") != std::string::npos) {
      ++past_limit;
      CHECK_THAT(w, Catch::StartsWith("the swing reaches 578.6 deg/s, beyond the part's linear limit of 450 deg/s"));
    }
  CHECK(past_limit == 1);
}

TEST_CASE("ADXRS620 with COUT = 10 nF has f_OUT = 88.4 Hz, the sheet's '80 Hz' [DS620 p.3, p.9]", "[parts6xx]") {
  const Design d = load_design(source_path("designs/adxrs620.json"));
  CHECK_FALSE(d.part.cmid_pin);
  const ChainSummary s = summarize(d);
  CHECK(s.f_out_hz == Approx(88.4).margin(0.05));
  CHECK(s.f_out_hz == Approx(1.0 / (two_pi * 180e3 * 10e-9)).epsilon(1e-12));
  // The internal pole sits at the bandwidth limit, 2500 Hz [DS620 p.3] (Eq. 1.12), in the
  // closed form and in the netlist's poles.
  CHECK(s.f_mid_hz == Approx(2500.0).epsilon(1e-12));
  REQUIRE(s.poles_hz.size() == 2);
  CHECK(s.poles_hz[0] == Approx(88.4194).epsilon(1e-4));
  CHECK(s.poles_hz[1] == Approx(2500.0).epsilon(1e-9));
  CHECK(s.sensitivity_v_per_dps == Approx(6.0e-3).epsilon(1e-9));
  CHECK(s.null_v == Approx(2.5).epsilon(1e-9));
}

TEST_CASE("ADXRS613: 12.5 mV/(deg/s), rated +/-150 deg/s, internal pole at 3000 Hz [DS613 p.3]", "[parts6xx]") {
  const Design d = load_design(source_path("designs/adxrs613.json"));
  const ChainSummary s = summarize(d);
  CHECK(s.sensitivity_v_per_dps == Approx(12.5e-3).epsilon(1e-9));
  CHECK(s.f_mid_hz == Approx(3000.0).epsilon(1e-12));
  const RatedRange r = rated_range(d, s.range);
  CHECK(r.rated_dps == 150.0);
  // Swing 0.25..4.75 V about 2.5 V at 12.5 mV/(deg/s) gives +/-180: the rated +/-150 is usable.
  CHECK(r.swing_max_dps == Approx(180.0).epsilon(1e-9));
  CHECK(r.usable_max_dps == 150.0);
  CHECK(r.usable_min_dps == -150.0);
}

TEST_CASE("ADXRS401 is rated +/-75 deg/s beside its +/-150 deg/s swing range [DS401 p.1, adxrs.md]", "[parts6xx]") {
  const Design d = load_design(source_path("designs/adxrs401.json"));
  const ChainSummary s = summarize(d);
  const RatedRange r = rated_range(d, s.range);
  CHECK(r.rated_dps == 75.0);
  CHECK(r.swing_max_dps == Approx(150.0).epsilon(1e-9));
  CHECK(r.swing_min_dps == Approx(-150.0).epsilon(1e-9));
  CHECK(r.usable_max_dps == 75.0);
  CHECK(rated_range_warning(r, -100.0, 100.0).find("rated range of +/-75 deg/s") != std::string::npos);
  CHECK(rated_range_warning(r, -75.0, 75.0).empty());
}

TEST_CASE("the rated range after REXT is capped at the part's rate limit (Eq. 1.16)", "[parts6xx]") {
  const Design d = parse(R"({"part": "adxrs401", "external": {"cmid": "100n", "cout": "22n", "rext": "20k"}})");
  const ChainSummary s = summarize(d);
  const RatedRange r = rated_range(d, s.range);
  CHECK(r.multiplier == Approx(10.0).epsilon(1e-12));
  CHECK(r.capped);
  CHECK(r.rated_dps == 300.0);  // the ADXRS401's rate_limit_dps, 4 x 75
}

TEST_CASE("VRATIO = 3.3 V scales null, sensitivity and swing by 3.3/5 [DS620 p.10]", "[parts6xx]") {
  const Design d5 = load_design(source_path("designs/adxrs620.json"));
  const Design d3 = load_design(source_path("designs/adxrs620_3v3.json"));
  REQUIRE(d3.vratio_v);
  CHECK(*d3.vratio_v == 3.3);
  const double k = 3.3 / 5.0;
  const ChainSummary s5 = summarize(d5), s3 = summarize(d3);
  CHECK(s3.sensitivity_v_per_dps == Approx(s5.sensitivity_v_per_dps * k).epsilon(1e-12));
  CHECK(s3.null_v == Approx(s5.null_v * k).epsilon(1e-12));
  CHECK(d3.part.output_min_v == Approx(0.25 * k).epsilon(1e-15));
  CHECK(d3.part.output_max_v == Approx(4.75 * k).epsilon(1e-15));
  // The range in deg/s is the same: null, sensitivity and swing all scale.
  CHECK(s3.range.max_dps == Approx(s5.range.max_dps).epsilon(1e-9));
  // The self-test and TEMP are ratiometric too [DS620 p.3 note 1].
  REQUIRE(d3.part.self_test);
  CHECK(*d3.part.self_test->st2_v.typ == Approx(0.450 * k).epsilon(1e-12));
  REQUIRE(d3.part.temp_output);
  CHECK(temp_output_v(*d3.part.temp_output, 25.0) == Approx(2.5 * k).epsilon(1e-12));
}

TEST_CASE("the self-test shift scales with ROUT'/ROUT: x0.647 at REXT = 330 kOhm (Eq. 1.14)", "[parts6xx]") {
  // No ADXRS150 self-test figure is sourced (docs/sources/adxrs6xx-figures.md, "Gaps"), so the
  // ADXRS150 part here carries user figures of -/+1 V to show the scaling.
  const Design d = parse(R"({"part": {"base": "adxrs150", "self_test": {"st1_mv": [null, -1000, null],
      "st2_mv": [null, 1000, null], "source": "user figures for the test"}},
      "external": {"cmid": "100n", "cout": "22n", "rext": "330k"}})");
  const ChainSummary s = summarize(d);
  const double k = 330.0 / (180.0 + 330.0);  // ROUT'/ROUT = 116.47k/180k (Eq. 1.2)
  CHECK(k == Approx(0.647).margin(5e-4));
  const Spread st1 = self_test_shift(d.part.self_test->st1_v, d.part.sensitivity_v_per_dps, s.sensitivity_v_per_dps);
  CHECK(*st1.typ == Approx(-1.0 * k).epsilon(1e-9));
  CHECK_FALSE(st1.min);
  // ADXRS620 at REXT 180 kOhm: the table's -650/-450/-250 mV halve [DS620 p.3].
  const Design d620 = parse(R"({"part": "adxrs620", "external": {"cout": "20n", "rext": "180k"}})");
  const ChainSummary s620 = summarize(d620);
  const Spread st = self_test_shift(d620.part.self_test->st1_v, d620.part.sensitivity_v_per_dps,
                                    s620.sensitivity_v_per_dps);
  CHECK(*st.min == Approx(-0.325).epsilon(1e-9));
  CHECK(*st.typ == Approx(-0.225).epsilon(1e-9));
  CHECK(*st.max == Approx(-0.125).epsilon(1e-9));
}

TEST_CASE("a self-test given in deg/s becomes a RATEOUT shift through the nominal S0 [DS642 p.3]", "[parts6xx]") {
  const Design d = load_design(source_path("designs/adxrs642_range.json"));
  REQUIRE(d.part.self_test);
  CHECK(*d.part.self_test->st1_v.typ == Approx(-45.0 * 7.0e-3).epsilon(1e-12));
}

TEST_CASE("the TEMP output model: 2.5 V at 25 C, 9 mV/C, 12.5 kOhm output [DS620 p.3] (Eq. 1.15)", "[parts6xx]") {
  const Design d = load_design(source_path("designs/adxrs620.json"));
  REQUIRE(d.part.temp_output);
  const TempOutput& t = *d.part.temp_output;
  CHECK(t.r_out_ohm == Approx(12.5e3).epsilon(1e-12));
  CHECK(temp_output_v(t, 35.0) == Approx(2.59).epsilon(1e-12));
  CHECK(temp_output_v(t, -15.0) == Approx(2.5 - 0.36).epsilon(1e-12));
  CHECK(temp_output_v(t, 25.0, 12.5e3) == Approx(1.25).epsilon(1e-12));  // a 12.5 kOhm load halves it
  CHECK(temp_from_output_c(t, 2.59) == Approx(35.0).epsilon(1e-12));
}

TEST_CASE("a part without CMID has no RSEN or CMID tolerance parameters", "[parts6xx][tolerance]") {
  const Design d = load_design(source_path("designs/adxrs620.json"));
  std::vector<std::string> names;
  for (const auto& p : tolerance_parameters(d)) names.push_back(p.name);
  CHECK(names == std::vector<std::string>{"S0", "VNULL0", "ROUT", "COUT"});
}

TEST_CASE("the new part keys are checked", "[parts6xx][design]") {
  CHECK_THROWS_WITH(parse(R"({"part": "adxrs620", "external": {"cmid": "100n", "cout": "10n"}})"),
                    Catch::Contains("/external/cmid: the ADXRS620 has no CMID pin"));
  CHECK_THROWS_WITH(parse(R"({"part": "adxrs150", "external": {"cout": "22n"}})"),
                    Catch::Contains("/external/cmid: missing"));
  CHECK_THROWS_WITH(parse(R"({"part": "adxrs150", "vratio_v": 3.3, "external": {"cmid": "100n", "cout": "22n"}})"),
                    Catch::Contains("/vratio_v: the part ADXRS150 is not ratiometric"));
  CHECK_THROWS_WITH(parse(R"({"part": "adxrs613", "vratio_v": 2.5, "external": {"cout": "10n"}})"),
                    Catch::Contains("/vratio_v:"));
  CHECK_THROWS_WITH(parse(R"({"part": "adxrs620", "vratio_v": 5.5, "external": {"cout": "10n"}})"),
                    Catch::Contains("/vratio_v:"));
  CHECK_THROWS_WITH(parse(R"({"part": {"base": "adxrs620", "bandwidth_limit_hz": null}, "external": {"cout": "10n"}})"),
                    Catch::Contains("/part/bandwidth_limit_hz: missing"));
  CHECK_THROWS_WITH(parse(R"({"part": {"base": "adxrs150", "bandwidth_limit_hz": 2000}, "external": {"cmid": "100n", "cout": "10n"}})"),
                    Catch::Contains("/part/bandwidth_limit_hz: is modelled only on a part without a CMID pin"));
  CHECK_THROWS_WITH(parse(R"({"part": {"base": "adxrs150", "vratio_min_v": 3}, "external": {"cmid": "100n", "cout": "10n"}})"),
                    Catch::Contains("/part/vratio_min_v: applies only to a ratiometric part"));
  CHECK_THROWS_WITH(parse(R"({"part": {"base": "adxrs620", "self_test": {"st1_mv": [1, 2], "st2_mv": [1, 2, 3], "source": "x"}}, "external": {"cout": "10n"}})"),
                    Catch::Contains("/part/self_test/st1_mv: must be [min, typ, max]"));
}

TEST_CASE("every 6xx part file loads and keeps the figures of its sheet", "[parts6xx][design]") {
  struct Row { const char* part; double s_mv, range, bw, vref_ratio; };
  for (const Row& row : {Row{"adxrs613", 12.5, 150, 3000, 5}, Row{"adxrs620", 6.0, 300, 2500, 5},
                         Row{"adxrs642", 7.0, 250, 2000, 5}, Row{"adxrs646", 9.0, 250, 1000, 6},
                         Row{"adxrs652", 7.0, 250, 2500, 5}}) {
    INFO(row.part);
    const Design d = parse(std::string(R"({"part": ")") + row.part + R"(", "external": {"cout": "10n"}})");
    CHECK(d.part.sensitivity_v_per_dps == Approx(row.s_mv * 1e-3).epsilon(1e-15));
    CHECK(d.part.range_dps == row.range);
    CHECK(d.part.bandwidth_limit_hz == row.bw);
    CHECK(d.part.vratio_ref_v == row.vref_ratio);
    CHECK(d.part.ratiometric);
    CHECK(d.part.self_test);
    CHECK(d.part.temp_output);
    CHECK(d.part.internal("ROUT").value == 180e3);
  }
}

TEST_CASE("the library gives the rated range and its warning: summarize, design_rnull, design_range (Eq. 1.16)",
          "[parts6xx][designer]") {
  const Design d = load_design(source_path("designs/adxrs401.json"));
  auto warned = [](const std::vector<std::string>& ws) {
    for (const auto& w : ws)
      if (w.find("reaches past the part's rated range") != std::string::npos) return true;
    return false;
  };
  const ChainSummary s = summarize(d);
  CHECK(s.rated.rated_dps == 75.0);
  CHECK(s.rated.swing_max_dps == s.range.max_dps);
  RnullRequest q;
  q.range_min_dps = -100.0;
  q.range_max_dps = 100.0;
  // Past the rated +/-75 deg/s design_rnull fits the REXT that extends the rating (issue 26);
  // forced, RNULL alone sizes it, and it warns and does not fit.
  const RnullDesign extended = design_rnull(d, q);
  REQUIRE(extended.rext_needed_ohm);
  CHECK(extended.rated.rated_dps >= 100.0);
  CHECK(extended.fits);
  CHECK_FALSE(warned(extended.warnings));
  q.force = true;
  const RnullDesign rn = design_rnull(d, q);
  CHECK_FALSE(rn.fits);
  CHECK(rn.binding.find("rated range") != std::string::npos);
  q.force = false;
  const RatedRange at = rated_range(d.part, rn.rout_eff_ohm, rn.range_min_dps, rn.range_max_dps);
  CHECK(rn.rated.rated_dps == at.rated_dps);
  CHECK(rn.rated.swing_max_dps == rn.range_max_dps);  // RNULL's range is RATEOUT's
  CHECK(warned(rn.warnings));
  q.range_min_dps = -60.0;
  q.range_max_dps = 60.0;
  CHECK_FALSE(warned(design_rnull(d, q).warnings));
  RangeRequest fs;
  fs.full_scale_dps = 200.0;
  const RangeDesign rg = design_range(d, fs);
  CHECK(rg.rated.rated_dps == Approx(75.0 * rg.range_multiplier).epsilon(1e-12));
  CHECK(rg.rated.swing_min_dps == rg.range_min_dps);
  // The rating is a requirement (issue 26): the REXT is the one at which the rated range reaches
  // the full scale too (before: +/-100.2 deg/s rated and a warning).
  CHECK(rg.rated.rated_dps >= 200.0 * (1.0 - 1e-9));
  CHECK_FALSE(warned(rg.warnings));
  // A REXT alone asks for no range: no rated-range warning.
  RangeRequest rx;
  rx.rext_ohm = 180e3;
  CHECK_FALSE(warned(design_range(d, rx).warnings));
}

TEST_CASE("VS and VRATIO apart: --set vratio_v, the part file referenced, the op-amps' own supply (issue 26 item 2)",
          "[parts6xx]") {
  // --set vratio_v=3.3 on the 5 V design gives the shipped 3.3 V design's figures (Eq. 1.13).
  const Design d3 = load_design(source_path("designs/adxrs620_3v3.json"));
  const Design set = load_design_with(source_path("designs/adxrs620.json"), {parse_override("vratio_v=3.3")});
  REQUIRE(set.vratio_v);
  CHECK(*set.vratio_v == 3.3);
  CHECK(set.part.sensitivity_v_per_dps == d3.part.sensitivity_v_per_dps);
  CHECK(set.part.null_v == d3.part.null_v);
  CHECK(set.part.supply_v == 5.0);  // VS stays the part's 5 V AVCC
  CHECK_THROWS_WITH(load_design_with(source_path("designs/adxrs150.json"), {parse_override("vratio_v=3.3")}),
                    Catch::Contains("vratio_v=3.3") && Catch::Contains("not ratiometric"));
  // The written design names the part file: read back, its figures are the file's at VRATIO, x0.66.
  const std::string text = design_json(d3);
  CHECK(text.find("\"part\": \"adxrs620\"") != std::string::npos);
  CHECK(text.find("\"vratio_ref_v\"") == std::string::npos);
  const Design back = parse_design(text, source_path("designs/written.json"));
  CHECK(back.part.vratio_ref_v == 5.0);
  CHECK(*back.vratio_v / back.part.vratio_ref_v == Approx(0.66).epsilon(1e-15));
  CHECK(back.part.sensitivity_v_per_dps == d3.part.sensitivity_v_per_dps);
  // A changed figure is written as the part file's name and that key alone (a merge patch).
  Design moved = load_design(source_path("designs/adxrs150.json"));
  moved.part.null_v = 2.41;
  const std::string mtext = design_json(moved);
  CHECK(mtext.find("\"base\": \"adxrs150\"") != std::string::npos);
  CHECK(mtext.find("\"null_v\": 2.41") != std::string::npos);
  CHECK(mtext.find("\"sensitivity_mv_per_dps\"") == std::string::npos);
  CHECK(parse_design(mtext, source_path("designs/written.json")).part.null_v == 2.41);
  // An inline part is written in full.
  const Design inl = parse(R"({"part": {"base": "adxrs150", "null_v": 2.4}, "external": {"cmid": "100n", "cout": "22n"}})");
  CHECK(design_json(inl).find("\"base\": \"adxrs150\"") != std::string::npos);
  // The op-amp supply: the part's VS by default, its own key otherwise, and a catalogue stage's
  // swing follows it (Eq. 10.1).
  const std::string stage =
      R"("stages": [{"type": "opamp", "name": "U1", "in_p": "rateout", "in_n": "o", "out": "o", "model": "OPA320"}], "output": "o")";
  const Design at5 = parse(R"({"part": "adxrs620", "vratio_v": 3.3, "external": {"cout": "10n"}, )" + stage + "}");
  const Design at33 = parse(R"({"part": "adxrs620", "vratio_v": 3.3, "opamp_supply_v": 3.3, "external": {"cout": "10n"}, )" +
                            stage + "}");
  CHECK(opamp_supply_v_of(at5) == 5.0);
  CHECK(opamp_supply_v_of(at33) == 3.3);
  REQUIRE(at5.stages[0].swing_max_v);
  REQUIRE(at33.stages[0].swing_max_v);
  CHECK(*at5.stages[0].swing_max_v - *at33.stages[0].swing_max_v == Approx(1.7).epsilon(1e-12));
  const Design at33back = parse_design(design_json(at33), source_path("designs/written.json"));
  REQUIRE(at33back.opamp_supply_v);
  CHECK(*at33back.opamp_supply_v == 3.3);
}
