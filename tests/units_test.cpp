// Tests of the engineering-notation value parser.
#include <catch2/catch.hpp>

#include "gyrochain/error.hpp"
#include "gyrochain/units.hpp"

using gyrochain::parse_value;
using gyrochain::Unit;

TEST_CASE("suffixes scale values", "[units]") {
  CHECK(parse_value("22n") == 22e-9);  // correctly rounded, not 22 * 1e-9
  CHECK(parse_value("100n") == 100e-9);
  CHECK(parse_value("4.7u") == 4.7e-6);
  CHECK(parse_value("180k") == 180e3);
  CHECK(parse_value("4.7M") == Approx(4.7e6).epsilon(1e-15));
  CHECK(parse_value("1Meg") == 1e6);
  CHECK(parse_value("1meg") == 1e6);
  CHECK(parse_value("2m") == 2e-3);
  CHECK(parse_value("3u") == Approx(3e-6).epsilon(1e-15));
  CHECK(parse_value("5p") == Approx(5e-12).epsilon(1e-15));
  CHECK(parse_value("1e-9") == 1e-9);
  CHECK(parse_value("-2.5") == -2.5);
  CHECK(parse_value(" 10k ") == 10e3);
  CHECK(parse_value("4k7") == Approx(4700.0).epsilon(1e-15));
}

TEST_CASE("units after the suffix must match the expected unit", "[units]") {
  CHECK(parse_value("22nF", Unit::farad) == Approx(22e-9).epsilon(1e-15));
  CHECK(parse_value("1F", Unit::farad) == 1.0);
  CHECK(parse_value("180kohm", Unit::ohm) == 180e3);
  CHECK(parse_value("4.5Mohm", Unit::ohm) == 4.5e6);
  CHECK(parse_value("1MHz", Unit::hertz) == 1e6);
  CHECK(parse_value("2.5V", Unit::volt) == 2.5);
  CHECK(parse_value("10ms", Unit::second) == Approx(0.01).epsilon(1e-15));
  CHECK_THROWS_AS(parse_value("22nF", Unit::ohm), gyrochain::InputError);
  CHECK_THROWS_AS(parse_value("22nF"), gyrochain::InputError);
}

TEST_CASE("malformed values are rejected with the text quoted", "[units]") {
  for (const char* bad : {"", "abc", "nan", "inf", "-inf", "1e999", "1..2", "k", "22q", "1 k", "--1", "0x10"}) {
    INFO(bad);
    CHECK_THROWS_AS(parse_value(bad, Unit::ohm), gyrochain::InputError);
  }
  CHECK_THROWS_WITH(parse_value("22q", Unit::farad), Catch::Contains("\"22q\""));
}

TEST_CASE("shortest formatting round-trips", "[units]") {
  for (double v : {0.0125, 1.0 / 3.0, 180e3, 2.2e-8, -1e-300}) {
    CHECK(std::stod(gyrochain::format_shortest(v)) == v);
  }
  CHECK(gyrochain::format_engineering(22e-9, Unit::farad) == "22 nF");
  CHECK(gyrochain::format_engineering(180e3, Unit::ohm) == "180 kohm");
}

TEST_CASE("engineering formatting picks the prefix after rounding", "[units]") {
  // Before: the prefix was chosen on the unrounded value, so 1 ohm parallel to 180 kohm printed as
  // "1000 mohm" (range's and info's ROUT'), and at 3 digits 999.7 ohm as "1e+03 ohm".
  CHECK(gyrochain::format_engineering(0.999994, Unit::ohm) == "1 ohm");
  CHECK(gyrochain::format_engineering(999.7, Unit::ohm, 3) == "1 kohm");
  CHECK(gyrochain::format_engineering(-999.96e-9, Unit::farad) == "-1 uF");
  CHECK(gyrochain::format_engineering(999.94e-9, Unit::farad) == "999.9 nF");
  CHECK(gyrochain::format_engineering(999.6e3, Unit::ohm, 3) == "1 Mohm");
  CHECK(gyrochain::format_engineering(0.0, Unit::volt) == "0 V");
}

TEST_CASE("engineering formatting puts no prefix on a value past the prefixes' ends", "[units]") {
  // issue 26: rnull's refusal of a +/-1e300 deg/s range printed "ROUT' = 3.24e-278 fohm".
  CHECK(gyrochain::format_engineering(3.24e-278, Unit::ohm, 3) == "3.24e-278 ohm");
  CHECK(gyrochain::format_engineering(2e20, Unit::ohm) == "2e+20 ohm");
  CHECK(gyrochain::format_engineering(-5e-17, Unit::farad) == "-5e-17 F");
  CHECK(gyrochain::format_engineering(1e-15, Unit::farad) == "1 fF");
  CHECK(gyrochain::format_engineering(4.7e-15, Unit::farad) == "4.7 fF");
  CHECK(gyrochain::format_engineering(999e12, Unit::ohm) == "999 Tohm");
  CHECK(gyrochain::format_engineering(0.0, Unit::volt) == "0 V");
  // The prefix is the rounded value's: ROUT || 1 mohm = 0.99999999999 mohm was "1000 uohm".
  CHECK(gyrochain::format_engineering(0.99999999999444e-3, Unit::ohm) == "1 mohm");
  CHECK(gyrochain::format_engineering(999.96, Unit::ohm) == "1 kohm");
  CHECK(gyrochain::format_engineering(999.94, Unit::ohm) == "999.9 ohm");
}

TEST_CASE("a space before a unit, as a BOM writes it, is read, before a bare suffix it is not", "[units]") {
  CHECK(parse_value("47 nF", Unit::farad) == parse_value("47n", Unit::farad));
  CHECK(parse_value("4.7 k\xCE\xA9", Unit::ohm) == parse_value("4.7k", Unit::ohm));
  CHECK(parse_value("4.7 kohm", Unit::ohm) == parse_value("4.7k", Unit::ohm));
  CHECK(parse_value("10  F", Unit::farad) == 10.0);
  CHECK_THROWS_WITH(parse_value("1 k", Unit::ohm), Catch::Contains("a space may only come before a unit"));
  CHECK_THROWS_WITH(parse_value("47 nV", Unit::farad), Catch::Contains("a space may only come before a unit"));
}

TEST_CASE("an exponent at strtol's limit with a prefix reads without overflow", "[units]") {
  // fuzz_value under UBSan: LONG_MAX + 6 for the M prefix was a signed overflow (the sanitizer
  // pass, -fno-sanitize-recover, stops on it); a zero mantissa is 0 at any exponent.
  CHECK(parse_value("0e9223372036854775807M") == 0.0);
  CHECK(parse_value("0e-9223372036854775808p") == 0.0);
  CHECK(parse_value("0e9223372036854775807k", Unit::ohm) == 0.0);
}
