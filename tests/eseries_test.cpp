// E-series tables and look-up.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gyrochain/error.hpp"
#include "gyrochain/eseries.hpp"

using namespace gyrochain;

TEST_CASE("E-series tables have the IEC 60063 sizes and values", "[eseries]") {
  CHECK(eseries_mantissas(ESeries::e6).size() == 6);
  CHECK(eseries_mantissas(ESeries::e12).size() == 12);
  CHECK(eseries_mantissas(ESeries::e24).size() == 24);
  CHECK(eseries_mantissas(ESeries::e48).size() == 48);
  CHECK(eseries_mantissas(ESeries::e96).size() == 96);
  CHECK(eseries_mantissas(ESeries::e192).size() == 192);
  const auto e24 = eseries_mantissas(ESeries::e24);
  // The historical E24 values that the rounded geometric series would give differently.
  int differ = 0;
  for (std::size_t i = 0; i < e24.size(); ++i)
    if (e24[i] != static_cast<int>(std::lround(10.0 * std::pow(10.0, static_cast<double>(i) / 24.0)))) ++differ;
  CHECK(differ == 8);  // 27 30 33 36 39 43 47 82 (geometric: 26 29 32 35 38 42 46 83)
  for (int v : {27, 33, 47, 82}) CHECK(std::find(e24.begin(), e24.end(), v) != e24.end());
  const auto e6 = eseries_mantissas(ESeries::e6);
  CHECK(std::vector<int>(e6.begin(), e6.end()) == std::vector<int>{10, 15, 22, 33, 47, 68});
  const auto e12 = eseries_mantissas(ESeries::e12);
  CHECK(std::vector<int>(e12.begin(), e12.end()) == std::vector<int>{10, 12, 15, 18, 22, 27, 33, 39, 47, 56, 68, 82});
  // E48..E192: the rounded geometric series, except E192's 920; E96 and E48 are every 2nd / 4th.
  const auto e192 = eseries_mantissas(ESeries::e192);
  for (std::size_t i = 0; i < 192; ++i) {
    const int g = static_cast<int>(std::lround(100.0 * std::pow(10.0, static_cast<double>(i) / 192.0)));
    CHECK(e192[i] == (g == 919 ? 920 : g));
  }
  for (std::size_t i = 0; i < 96; ++i) CHECK(eseries_mantissas(ESeries::e96)[i] == e192[2 * i]);
  for (std::size_t i = 0; i < 48; ++i) CHECK(eseries_mantissas(ESeries::e48)[i] == e192[4 * i]);
  CHECK(eseries_decade(ESeries::e12)[5] == 2.7);
}

TEST_CASE("E-series bracketing and nearest across decades", "[eseries]") {
  auto b = eseries_bracket(4.9e3, ESeries::e12);
  CHECK(b.below == 4.7e3);
  CHECK(b.above == 5.6e3);
  b = eseries_bracket(9.5e3, ESeries::e12);  // across the decade edge
  CHECK(b.below == 8.2e3);
  CHECK(b.above == 10e3);
  b = eseries_bracket(0.99, ESeries::e6);
  CHECK(b.below == 0.68);
  CHECK(b.above == 1.0);
  b = eseries_bracket(4.7e-9, ESeries::e24);  // on a value: both sides equal, bit-exact
  CHECK(b.below == 4.7e-9);
  CHECK(b.above == 4.7e-9);
  b = eseries_bracket(360e3, ESeries::e96);
  CHECK(b.below == 357e3);
  CHECK(b.above == 365e3);
  CHECK(eseries_nearest(360e3, ESeries::e96) == 357e3);
  CHECK(eseries_nearest(4.5e6, ESeries::e96) == 4.53e6);
  CHECK(eseries_nearest(21.8e-9, ESeries::e12) == 22e-9);
  CHECK(eseries_nearest(19.8e-9, ESeries::e12) == 18e-9);  // ratio: 19.8/18 = 1.100 < 22/19.8 = 1.111
  CHECK(eseries_nearest(9.18e5, ESeries::e192) == 9.20e5);
  CHECK(eseries_bracket(1e-15, ESeries::e6).below == 1e-15);
  CHECK(eseries_bracket(3.0e12, ESeries::e6).above == 3.3e12);
}

TEST_CASE("E-series names and bad values", "[eseries]") {
  CHECK(parse_eseries("E96") == ESeries::e96);
  CHECK(parse_eseries("e12") == ESeries::e12);
  CHECK(std::string(to_string(ESeries::e192)) == "E192");
  CHECK_THROWS_AS(parse_eseries("E7"), InputError);
  CHECK_THROWS_WITH(parse_eseries("E7"), Catch::Contains("unknown series"));
  CHECK_THROWS_AS(eseries_bracket(0.0, ESeries::e12), InputError);
  CHECK_THROWS_AS(eseries_nearest(-1.0, ESeries::e12), InputError);
  CHECK_THROWS_AS(eseries_nearest(INFINITY, ESeries::e12), InputError);
}
