// IEC 60063 preferred-number tables and nearest/bracketing look-up across decades.
#include "gyrochain/eseries.hpp"

#include <array>
#include <cctype>
#include <cmath>

#include "gyrochain/error.hpp"
#include "gyrochain/units.hpp"

namespace gyrochain {

namespace {

// IEC 60063 tables. E6 to E24 are the historical values, not round(10^(i/n)) (Eq. 7.1).
constexpr std::array<int, 6> e6 = {10, 15, 22, 33, 47, 68};
constexpr std::array<int, 12> e12 = {10, 12, 15, 18, 22, 27, 33, 39, 47, 56, 68, 82};
constexpr std::array<int, 24> e24 = {10, 11, 12, 13, 15, 16, 18, 20, 22, 24, 27, 30,
                                     33, 36, 39, 43, 47, 51, 56, 62, 68, 75, 82, 91};
constexpr std::array<int, 48> e48 = {
    100, 105, 110, 115, 121, 127, 133, 140, 147, 154, 162, 169, 178, 187, 196, 205,
    215, 226, 237, 249, 261, 274, 287, 301, 316, 332, 348, 365, 383, 402, 422, 442,
    464, 487, 511, 536, 562, 590, 619, 649, 681, 715, 750, 787, 825, 866, 909, 953};
constexpr std::array<int, 96> e96 = {
    100, 102, 105, 107, 110, 113, 115, 118, 121, 124, 127, 130, 133, 137, 140, 143,
    147, 150, 154, 158, 162, 165, 169, 174, 178, 182, 187, 191, 196, 200, 205, 210,
    215, 221, 226, 232, 237, 243, 249, 255, 261, 267, 274, 280, 287, 294, 301, 309,
    316, 324, 332, 340, 348, 357, 365, 374, 383, 392, 402, 412, 422, 432, 442, 453,
    464, 475, 487, 499, 511, 523, 536, 549, 562, 576, 590, 604, 619, 634, 649, 665,
    681, 698, 715, 732, 750, 768, 787, 806, 825, 845, 866, 887, 909, 931, 953, 976};
// E192 has one exception to round(100 * 10^(i/192)): 920, not 919.
constexpr std::array<int, 192> e192 = {
    100, 101, 102, 104, 105, 106, 107, 109, 110, 111, 113, 114, 115, 117, 118, 120,
    121, 123, 124, 126, 127, 129, 130, 132, 133, 135, 137, 138, 140, 142, 143, 145,
    147, 149, 150, 152, 154, 156, 158, 160, 162, 164, 165, 167, 169, 172, 174, 176,
    178, 180, 182, 184, 187, 189, 191, 193, 196, 198, 200, 203, 205, 208, 210, 213,
    215, 218, 221, 223, 226, 229, 232, 234, 237, 240, 243, 246, 249, 252, 255, 258,
    261, 264, 267, 271, 274, 277, 280, 284, 287, 291, 294, 298, 301, 305, 309, 312,
    316, 320, 324, 328, 332, 336, 340, 344, 348, 352, 357, 361, 365, 370, 374, 379,
    383, 388, 392, 397, 402, 407, 412, 417, 422, 427, 432, 437, 442, 448, 453, 459,
    464, 470, 475, 481, 487, 493, 499, 505, 511, 517, 523, 530, 536, 542, 549, 556,
    562, 569, 576, 583, 590, 597, 604, 612, 619, 626, 634, 642, 649, 657, 665, 673,
    681, 690, 698, 706, 715, 723, 732, 741, 750, 759, 768, 777, 787, 796, 806, 816,
    825, 835, 845, 856, 866, 876, 887, 898, 909, 920, 931, 942, 953, 965, 976, 988};

// 10^k exactly for |k| <= 22, so that 47 * 10^-10 is the double nearest 4.7e-9.
double scaled(int mantissa, int exponent) {
  static constexpr std::array<double, 23> pow10 = {
      1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const double m = static_cast<double>(mantissa);
  if (exponent >= 0) return exponent <= 22 ? m * pow10[static_cast<std::size_t>(exponent)] : m * std::pow(10.0, exponent);
  return -exponent <= 22 ? m / pow10[static_cast<std::size_t>(-exponent)] : m * std::pow(10.0, exponent);
}

int digits_of(ESeries s) { return s == ESeries::e6 || s == ESeries::e12 || s == ESeries::e24 ? 2 : 3; }

void check_value(double value) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw InputError("E-series look-up needs a positive finite value, got " + format_shortest(value));
}

}  // namespace

const char* to_string(ESeries s) {
  switch (s) {
    case ESeries::e6: return "E6";
    case ESeries::e12: return "E12";
    case ESeries::e24: return "E24";
    case ESeries::e48: return "E48";
    case ESeries::e96: return "E96";
    case ESeries::e192: return "E192";
  }
  return "E?";
}

ESeries parse_eseries(std::string_view name) {
  std::string u;
  for (char c : name) u += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  for (ESeries s : {ESeries::e6, ESeries::e12, ESeries::e24, ESeries::e48, ESeries::e96, ESeries::e192})
    if (u == to_string(s)) return s;
  throw InputError("unknown series \"" + std::string(name) + "\" (allowed: E6, E12, E24, E48, E96, E192)");
}

std::span<const int> eseries_mantissas(ESeries s) {
  switch (s) {
    case ESeries::e6: return e6;
    case ESeries::e12: return e12;
    case ESeries::e24: return e24;
    case ESeries::e48: return e48;
    case ESeries::e96: return e96;
    case ESeries::e192: return e192;
  }
  return e12;
}

std::vector<double> eseries_decade(ESeries s) {
  std::vector<double> out;
  for (int m : eseries_mantissas(s)) out.push_back(scaled(m, 1 - digits_of(s)));
  return out;
}

ESeriesBracket eseries_bracket(double value, ESeries s) {
  check_value(value);
  const auto table = eseries_mantissas(s);
  const int digits = digits_of(s);
  // Candidates from the decade below to the decade above the estimate, so that a log10 rounded
  // the wrong way at a decade edge cannot miss the neighbour.
  const int decade = static_cast<int>(std::floor(std::log10(value)));
  ESeriesBracket b{0.0, 0.0};
  for (int d = decade - 1; d <= decade + 1; ++d)
    for (int m : table) {
      const double v = scaled(m, d - digits + 1);
      if (std::fabs(v - value) <= 1e-9 * value) return {v, v};
      if (v < value && v > b.below) b.below = v;
      if (v > value && (b.above == 0.0 || v < b.above)) b.above = v;
    }
  return b;
}

double eseries_nearest(double value, ESeries s) {
  const ESeriesBracket b = eseries_bracket(value, s);
  // Eq. 7.2: nearest in ratio.
  return std::log(value / b.below) < std::log(b.above / value) ? b.below : b.above;
}

}  // namespace gyrochain
