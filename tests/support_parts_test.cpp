// Tests of the gyro's support parts (designs/parts/*.json "support", designs/README.md "Support
// parts"): read from the part files with their sources, kept by the written design, and in the BOM.
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "gyrochain/bom.hpp"
#include "gyrochain/design.hpp"
#include "gyrochain/error.hpp"
#include "test_util.hpp"

using namespace gyrochain;
using gyrochain::test::source_path;

namespace {

const SupportPart* find(const Part& p, const std::string& ref) {
  for (const SupportPart& s : p.support)
    if (s.ref == ref) return &s;
  return nullptr;
}

std::string part_with_support(const std::string& support) {
  return R"({"name": "t", "part": {"base": "adxrs620", "support": )" + support + R"(},
    "external": {"cout": {"value": "10n"}}})";
}

}  // namespace

TEST_CASE("the ADXRS620 file lists its application circuit's parts with their sources", "[bom]") {
  const Design d = load_design(source_path("designs/adxrs620.json"));
  const Part& p = d.part;
  REQUIRE(p.support.size() == 8);
  const SupportPart* c = find(p, "CCP12");
  REQUIRE(c != nullptr);
  CHECK(c->kind == SupportKind::capacitor);
  CHECK(c->value == Approx(22e-9));
  CHECK(c->pins == std::vector<std::string>{"CP1", "CP2"});
  CHECK_THAT(c->source, Catch::Contains("ADXRS620 data sheet Rev. B") && Catch::Contains("Table 3"));
  CHECK(*c->max_v == 20.0);
  CHECK(find(p, "CCP5")->value == Approx(100e-9));
  CHECK(find(p, "ST1")->kind == SupportKind::connection);
  CHECK_THAT(find(p, "ST1")->role, Catch::Contains("never be greater than AVCC"));
}

TEST_CASE("the ADXRS642 and ADXRS646 files take their pump capacitors from their own Table 3", "[bom]") {
  // DS642 Rev. B and DS646-EP Rev. B Table 3 (p.6): CP1-CP4 22 nF, CP5 100 nF; their Figure 1
  // was not readable, so the decoupling is marked an assumption (docs/sources/adxrs-datasheets.md).
  for (const auto& [file, sheet] : {std::pair{"designs/adxrs642_range.json", "ADXRS642 data sheet Rev. B"},
                                    std::pair{"designs/adxrs646.json", "ADXRS646-EP data sheet Rev. B"}}) {
    INFO(file);
    const Part& p = load_design(source_path(file)).part;
    CHECK(p.support_unconfirmed.empty());
    REQUIRE(p.support.size() == 8);
    for (const char* ref : {"CCP12", "CCP34", "CCP5"}) {
      const SupportPart* c = find(p, ref);
      REQUIRE(c != nullptr);
      CHECK(c->value == Approx(std::string(ref) == "CCP5" ? 100e-9 : 22e-9));
      CHECK(*c->max_v == 20.0);
      CHECK_THAT(c->source, Catch::Contains(sheet) && Catch::Contains("p.6 Table 3"));
    }
    CHECK(find(p, "CCP12")->pins == std::vector<std::string>{"CP1", "CP2"});
    CHECK(find(p, "CCP34")->pins == std::vector<std::string>{"CP3", "CP4"});
    CHECK_THAT(find(p, "CAVCC")->source, Catch::Contains("not") && Catch::Contains("Figure 1"));
    CHECK(find(p, "ST2")->kind == SupportKind::connection);
  }
}

TEST_CASE("every shipped part file lists its support parts or says why not", "[bom]") {
  for (const char* model : {"adxrs150", "adxrs300", "adxrs401", "adxrs613", "adxrs620", "adxrs642", "adxrs646",
                            "adxrs652"}) {
    const std::string head = std::string(R"({"name": "t", "part": ")") + model + R"(", "external": {)";
    const std::string tail = R"("cout": {"value": "10n"}}})";
    Design d;
    try {
      d = parse_design(head + R"("cmid": {"value": "100n"}, )" + tail, source_path("designs/inline.json"));
    } catch (const InputError&) {  // a part without the CMID pin (the ADXRS6xx)
      d = parse_design(head + tail, source_path("designs/inline.json"));
    }
    INFO(model);
    CHECK((d.part.support.empty() != d.part.support_unconfirmed.empty()));
    for (const SupportPart& s : d.part.support) CHECK(!s.source.empty());
  }
}

TEST_CASE("the BOM has the gyro's support parts, and says when they are unconfirmed", "[bom]") {
  const std::vector<BomLine> bom = bill_of_materials(load_design(source_path("designs/adxrs620.json")));
  bool cp5 = false, st1 = false;
  for (const BomLine& b : bom) {
    if (b.ref == "CCP5")
      cp5 = b.kind == BomKind::capacitor && b.value_text == "100 nF" &&
            b.voltage_text.rfind("50 V (at least twice the 20 V its pins reach: p.9: the resonator needs 18 V to 20 V", 0) == 0;
    if (b.ref == "ST1") st1 = b.kind == BomKind::connection && b.role.find("self-test 1") != std::string::npos;
  }
  CHECK(cp5);
  CHECK(st1);
  const std::vector<BomLine> old = bill_of_materials(load_design(source_path("designs/adxrs150.json")));
  bool note = false;
  for (const BomLine& b : old) note = note || (b.kind == BomKind::note && b.role.find("support parts") != std::string::npos);
  CHECK(note);
}

TEST_CASE("the written design keeps the part's support parts", "[bom]") {
  const Design d = load_design(source_path("designs/adxrs620.json"));
  const Design again = parse_design(design_json(d), source_path("designs/inline.json"));
  REQUIRE(again.part.support.size() == d.part.support.size());
  CHECK(again.part.support[0].value == d.part.support[0].value);
  CHECK(*again.part.support[0].max_v == *d.part.support[0].max_v);
  CHECK(!again.part.support[0].tolerance);  // the ADXRS620 sheet gives none: none written
  const Design d646 = load_design(source_path("designs/adxrs646.json"));
  const Design again646 = parse_design(design_json(d646), source_path("designs/inline.json"));
  REQUIRE(again646.part.support[0].tolerance);
  CHECK(*again646.part.support[0].tolerance == *d646.part.support[0].tolerance);
}

TEST_CASE("a support capacitor's tolerance is the one its sheet prints, else none", "[bom]") {
  // DS646-EP Rev. B p.6 Table 3: CP1 to CP5 "(±5%)"; the other sheets' Table 3 print the values
  // alone, and the decoupling capacitors are no sheet's table row.
  const Part& p646 = load_design(source_path("designs/adxrs646.json")).part;
  for (const char* ref : {"CCP12", "CCP34", "CCP5"}) {
    INFO(ref);
    REQUIRE(find(p646, ref)->tolerance);
    CHECK(*find(p646, ref)->tolerance == Approx(0.05));
    CHECK_THAT(find(p646, ref)->source, Catch::Contains("(+/-5%)"));
  }
  for (const char* ref : {"CAVCC", "CVDD", "CVRATIO"}) CHECK(!find(p646, ref)->tolerance);
  for (const char* file : {"designs/adxrs613.json", "designs/adxrs620.json", "designs/adxrs642_range.json",
                           "designs/adxrs652_range.json"})
    for (const SupportPart& s : load_design(source_path(file)).part.support) {
      INFO(file << " " << s.ref);
      CHECK(!s.tolerance);
    }
}

TEST_CASE("a bad support tolerance_percent is refused naming the key", "[bom]") {
  const auto with = [](const std::string& tol) {
    return part_with_support(R"({"source": "s", "parts": [{"ref": "C1", "kind": "capacitor", "value": "1n",
        "tolerance_percent": )" + tol + R"(, "pins": ["A"], "role": "r", "source": "s"}]})");
  };
  const std::string at = "/part/support/parts/0/tolerance_percent: ";
  for (const char* bad : {"-5", "0", "100", "\"NaN\"", "\"five\"", "true"}) {
    INFO(bad);
    CHECK_THROWS_WITH(parse_design(with(bad), source_path("designs/inline.json")), Catch::Contains(at));
  }
  CHECK_THROWS_WITH(parse_design(part_with_support(R"({"source": "s", "parts": [{"ref": "ST1", "kind": "connection",
                        "tolerance_percent": 5, "pins": ["ST1"], "role": "r", "source": "s"}]})"),
                                 source_path("designs/inline.json")),
                    Catch::Contains(at + "a connection has no tolerance"));
  CHECK(*parse_design(with("2.5"), source_path("designs/inline.json")).part.support[0].tolerance == Approx(0.025));
}

TEST_CASE("bad support entries are refused naming the key", "[bom]") {
  CHECK_THROWS_WITH(parse_design(part_with_support(R"({"source": "s", "parts": [{"ref": "R1", "kind": "resistor",
                        "pins": ["A"], "role": "r", "source": "s"}]})"), source_path("designs/inline.json")),
                    Catch::Contains("/part/support/parts/0/kind: must be \"capacitor\" or \"connection\""));
  CHECK_THROWS_WITH(parse_design(part_with_support(R"({"source": "s", "parts": [{"ref": "C1", "kind": "capacitor",
                        "value": "1n", "pins": ["A"], "role": "r", "source": ""}]})"), source_path("designs/inline.json")),
                    Catch::Contains("/part/support/parts/0/source: must cite"));
  CHECK_THROWS_WITH(parse_design(R"({"name": "t", "part": {"base": "adxrs150", "support": {"unconfirmed": ""}},
                        "external": {"cmid": {"value": "100n"}, "cout": {"value": "22n"}}})", source_path("designs/inline.json")),
                    Catch::Contains("/part/support/unconfirmed: must say why"));
}
