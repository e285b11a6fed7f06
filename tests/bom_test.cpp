// Bill of materials: order, values in engineering notation, tolerances, the series of each tolerance.
#include <catch2/catch.hpp>

#include "gyrochain/bom.hpp"
#include "test_util.hpp"

using namespace gyrochain;
using gyrochain::test::source_path;

TEST_CASE("bom: adxrs150_adc, part first, its support parts, then CMID, COUT and the stages in order", "[bom]") {
  const Design d = load_design(source_path("designs/adxrs150_adc.json"));
  const auto bom = bill_of_materials(d);
  REQUIRE(bom.size() == 9);
  CHECK(bom[0].ref == "U1");
  CHECK(bom[0].kind == BomKind::gyro);
  CHECK(bom[0].value_text == "ADXRS150");
  // The part's support parts next: the ADXRS150's are unconfirmed, and the BOM says so.
  CHECK(bom[1].kind == BomKind::note);
  CHECK(bom[1].role.find("support parts") != std::string::npos);
  CHECK(bom[2].ref == "CMID");
  CHECK(bom[2].value_text == "100 nF");
  CHECK(bom[2].tolerance == 0.10);
  CHECK(series_name(bom[2]) == "E12");  // 10 %: E12, though 100 nF is in E6 too
  CHECK(bom[3].ref == "COUT");
  CHECK(bom[3].value_text == "22 nF");
  CHECK(bom[4].ref == "RAA");
  CHECK(bom[4].kind == BomKind::resistor);
  CHECK(bom[4].value == 10e3);
  CHECK(bom[4].value_text == "10 kohm");
  CHECK(bom[5].ref == "CAA");
  CHECK(bom[5].value_text == "47 nF");
  CHECK(bom[6].ref == "UBUF");
  CHECK(bom[6].kind == BomKind::opamp);
  CHECK(bom[6].value_text == "A0 100000, GBW 1 MHz");
  CHECK_FALSE(bom[6].series.has_value());
  CHECK(bom[7].ref == "RDIV1");
  CHECK(bom[7].tolerance == Approx(0.001));
  CHECK(bom[8].ref == "RDIV2");
  CHECK(bom[8].value_text == "20 kohm");
  CHECK(series_name(bom[4]) == "E96");   // 1 %: not "E6", which reads as a 20 % part (issue 27)
  CHECK(series_name(bom[8]) == "E192");  // 0.1 %
}

TEST_CASE("bom: REXT and RNULL, and the series of each tolerance that holds the value", "[bom]") {
  Design d = load_design(source_path("designs/adxrs150.json"));
  d.part.support_unconfirmed.clear();  // no support line: the external parts follow U1 (tested above)
  d.rext = Component{267e3, 0.01, ""};
  d.rnull = Component{4.99e6, 0.01, ""};
  d.rnull_to = NullRail::supply;
  d.cout.value = 27e-9;
  auto bom = bill_of_materials(d);
  REQUIRE(bom.size() == 5);
  CHECK(series_name(bom[2]) == "E12");  // 27 nF
  CHECK(bom[3].ref == "REXT");
  CHECK(bom[3].value_text == "267 kohm");
  CHECK(series_name(bom[3]) == "E96");  // 267 is in E96, not in E48
  CHECK(bom[4].ref == "RNULL");
  CHECK(bom[4].value_text == "4.99 Mohm");
  CHECK(series_name(bom[4]) == "E96");
  CHECK(bom[4].role.find("VS") != std::string::npos);
  const std::vector<std::pair<double, const char*>> cases = {
      {1.5e3, "E96"}, {1.8e3, "E24"}, {9.1e3, "E24"}, {1.05e3, "E96"}, {1.02e3, "E96"}, {1.01e3, ""}, {1.234e3, ""}};
  for (const auto& [value, series] : cases) {
    INFO(value);
    d.rext->value = value;  // at 1 %: E96, else the nearest coarser series holding it
    CHECK(series_name(bill_of_materials(d)[3]) == series);
  }
  const std::vector<std::pair<double, const char*>> by_tolerance = {
      {0.20, "E6"}, {0.25, "E6"}, {0.10, "E12"}, {0.05, "E24"}, {0.02, "E48"}, {0.01, "E96"}, {0.005, "E192"}, {0.001, "E192"}};
  d.rext->value = 10e3;
  for (const auto& [tolerance, series] : by_tolerance) {
    INFO(tolerance);
    d.rext->tolerance = tolerance;
    CHECK(series_name(bill_of_materials(d)[3]) == series);
  }
  d.rext->tolerance = 0.005;
  d.rext->value = 1.01e3;
  CHECK(bill_of_materials(d)[3].series == ESeries::e192);
}

TEST_CASE("bom: a part without a CMID pin lists no CMID (its pole is internal, Eq. 1.12)", "[bom]") {
  for (const char* f : {"designs/adxrs620.json", "designs/adxrs646.json", "designs/adxrs613.json"}) {
    const Design d = load_design(source_path(f));
    REQUIRE_FALSE(d.part.cmid_pin);
    const auto bom = bill_of_materials(d);
    // After the gyro its support parts (or the note that they are unconfirmed), then COUT.
    const std::size_t support = d.part.support.size() + (d.part.support_unconfirmed.empty() ? 0 : 1);
    REQUIRE(bom.size() >= 2 + support);
    CHECK(bom[0].ref == "U1");
    CHECK(bom[1 + support].ref == "COUT");
    for (const auto& line : bom) CHECK(line.ref != "CMID");
  }
}

TEST_CASE("bom: each capacitor's dielectric and voltage rating (Eq. 9.22)", "[bom]") {
  CHECK(capacitor_dielectric(100e-9) == Dielectric::c0g_np0);
  CHECK(capacitor_dielectric(47e-9) == Dielectric::c0g_np0);
  CHECK(capacitor_dielectric(120e-9) == Dielectric::film_pps);
  CHECK(std::string(to_string(Dielectric::c0g_np0)) == "C0G/NP0");
  CHECK(std::string(to_string(Dielectric::film_pps)) == "film (PPS)");
  CHECK(capacitor_voltage_rating(5.0) == 10.0);
  CHECK(capacitor_voltage_rating(3.3) == 10.0);  // 6.6 V: the next rating past 6.3 V
  CHECK(capacitor_voltage_rating(3.0) == 6.3);
  CHECK(capacitor_voltage_rating(12.0) == 25.0);
  Design d = load_design(source_path("designs/adxrs150_adc.json"));
  d.cout.value = 1.5e-6;
  int caps = 0;
  for (const BomLine& b : bill_of_materials(d)) {
    if (b.kind != BomKind::capacitor) {
      CHECK(!b.dielectric);
      continue;
    }
    ++caps;
    CHECK(b.voltage_rating_v == 10.0);  // the ADXRS150 runs from 5 V
    CHECK(b.dielectric == (b.value > 100e-9 ? Dielectric::film_pps : Dielectric::c0g_np0));
    if (b.ref == "COUT") CHECK(b.dielectric == Dielectric::film_pps);
  }
  CHECK(caps >= 3);
}

TEST_CASE("bom: the ADC pin's charge reservoir above 100 nF is X7R, not a film part no 0603 chip is (Eq. 9.22, 9.24)",
          "[bom]") {
  CHECK(capacitor_dielectric(1.5e-6, true) == Dielectric::x7r);
  CHECK(capacitor_dielectric(68e-9, true) == Dielectric::c0g_np0);  // C0G where the rule has it
  CHECK(capacitor_dielectric(1.5e-6) == Dielectric::film_pps);       // a filter capacitor keeps film
  CHECK(std::string(to_string(Dielectric::x7r)) == "X7R");
  // A 1.5 uF CRES, as the ADXRS620 16-bit requirements give (before: "film (PPS)" in an 0603 chip).
  Design d = load_design(source_path("tests/data/adxrs150_fourth_order.json"));
  StageElement* cres = nullptr;
  for (StageElement& e : d.stages)
    if (e.name == "CRES") cres = &e;
  REQUIRE(cres);
  cres->value = 1.5e-6;
  int seen = 0;
  for (const BomLine& b : bill_of_materials(d))
    if (b.ref == "CRES") {
      ++seen;
      CHECK(b.dielectric == Dielectric::x7r);
      CHECK_THAT(b.role, Catch::Contains("charge reservoir") && Catch::Contains("DC bias"));
    } else if (b.kind == BomKind::capacitor && b.value > 100e-9)
      CHECK(b.dielectric == Dielectric::film_pps);
  CHECK(seen == 1);
}

TEST_CASE("bom: a support capacitor carries its sheet's tolerance and its series, or says none is given (issue 26)", "[bom]") {
  // The ADXRS620 sheet gives its support capacitors a value and no tolerance: none is assumed (a
  // 10 % and its E12 were, before), and no series is named, since a series claims a tolerance.
  int caps = 0;
  for (const BomLine& b : bill_of_materials(load_design(source_path("designs/adxrs620.json")))) {
    if (b.ref.rfind("CCP", 0) != 0 && b.ref != "CAVCC" && b.ref != "CVDD" && b.ref != "CVRATIO") continue;
    ++caps;
    CHECK(!b.tolerance_given);
    CHECK(b.tolerance == 0.0);
    CHECK(!b.series);
  }
  CHECK(caps == 6);
  // The ADXRS646-EP's Table 3 (p.6) gives CP1 to CP5 +/-5 %: E24, 5 %'s series (22 nF and 100 nF
  // are E24 values); its decoupling, an assumption from the sister sheets, has none.
  caps = 0;
  for (const BomLine& b : bill_of_materials(load_design(source_path("designs/adxrs646.json")))) {
    INFO(b.ref);
    if (b.ref.rfind("CCP", 0) == 0) {
      ++caps;
      CHECK(b.tolerance_given);
      CHECK(b.tolerance == Approx(0.05));
      CHECK(b.series == ESeries::e24);
    } else if (b.ref == "CAVCC" || b.ref == "CVDD" || b.ref == "CVRATIO") {
      ++caps;
      CHECK(!b.tolerance_given);
      CHECK(!b.series);
    } else if (b.kind == BomKind::capacitor) {
      CHECK(b.tolerance_given);  // the design's own capacitors keep theirs
    }
  }
  CHECK(caps == 6);
}

TEST_CASE("a support capacitor whose pin sits above the supply is rated for its pin's voltage", "[bom]") {
  // The ADXRS620's charge pump makes 18 V to 20 V on CP1 to CP5 (its part file's max_v 20): a
  // 10 V part (2 x the 5 V supply) would be the wrong one to buy.
  const Design d = load_design(source_path("designs/adxrs620.json"));
  int pump = 0;
  for (const BomLine& b : bill_of_materials(d)) {
    if (b.ref.rfind("CCP", 0) == 0) {
      ++pump;
      CHECK(b.pin_max_v == 20.0);
      CHECK(b.voltage_rating_v == 50.0);  // the least standard rating >= 2 x 20 V
      // One wording in every listing: the rating to buy, the pin's voltage as its reason.
      CHECK(b.voltage_text.rfind("50 V (at least twice the 20 V its pins reach: p.9: ", 0) == 0);
    } else if (b.kind == BomKind::capacitor) {
      CHECK(b.voltage_text == "10 V");  // 2 x the 5 V supply
    }
  }
  CHECK(pump == 3);
}
