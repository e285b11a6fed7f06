// Engineering-notation value parser and formatters.
#include "gyrochain/units.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "gyrochain/error.hpp"
#include "numfmt.hpp"
#include "parse_double.hpp"

namespace gyrochain {

namespace {

struct Prefix {
  std::string_view text;
  double scale;
};

// Longest first so "Meg" wins over "M".
constexpr std::array<Prefix, 15> prefixes{{{"Meg", 1e6},
                                           {"meg", 1e6},
                                           {"MEG", 1e6},
                                           {"\xC2\xB5", 1e-6},  // µ (micro sign)
                                           {"\xCE\xBC", 1e-6},  // μ (Greek mu)
                                           {"f", 1e-15},
                                           {"p", 1e-12},
                                           {"n", 1e-9},
                                           {"u", 1e-6},
                                           {"m", 1e-3},
                                           {"k", 1e3},
                                           {"K", 1e3},
                                           {"M", 1e6},
                                           {"G", 1e9},
                                           {"T", 1e12}}};

bool unit_matches(std::string_view text, Unit unit) {
  switch (unit) {
    case Unit::ohm:
      return text == "ohm" || text == "Ohm" || text == "ohms" || text == "Ohms" || text == "R" ||
             text == "\xCE\xA9" || text == "\xE2\x84\xA6";
    case Unit::farad:
      return text == "F";
    case Unit::volt:
      return text == "V";
    case Unit::ampere:
      return text == "A";
    case Unit::hertz:
      return text == "Hz" || text == "hz";
    case Unit::second:
      return text == "s";
    case Unit::dps:
      return text == "dps";
    case Unit::percent:
      return text == "%";
    case Unit::none:
      return false;
  }
  return false;
}

std::string quoted(std::string_view text) {
  std::string q;
  q.reserve(text.size() + 2);
  q += '"';
  q += text;
  q += '"';
  return q;
}

}  // namespace

std::string_view unit_symbol(Unit unit) {
  switch (unit) {
    case Unit::ohm: return "ohm";
    case Unit::farad: return "F";
    case Unit::volt: return "V";
    case Unit::ampere: return "A";
    case Unit::hertz: return "Hz";
    case Unit::second: return "s";
    case Unit::dps: return "deg/s";
    case Unit::percent: return "%";
    case Unit::none: return "";
  }
  return "";
}

double parse_value(std::string_view text, Unit expected) {
  const std::string_view original = text;
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  if (text.empty()) throw InputError("empty value");
  // from_chars accepts "inf" and "nan"; a value must start like a decimal number.
  const char c0 = text.front();
  const bool starts_numeric = (c0 >= '0' && c0 <= '9') || c0 == '.' ||
                              ((c0 == '-' || c0 == '+') && text.size() > 1 &&
                               ((text[1] >= '0' && text[1] <= '9') || text[1] == '.'));
  if (!starts_numeric) throw InputError("not a number: " + quoted(original));
  const char* first = text.data();
  if (c0 == '+') ++first;
  const char* last = text.data() + text.size();
  double probe = 0.0;
  auto [ptr, ec] = parse_double(first, last, probe);
  if (ec == std::errc::result_out_of_range) throw InputError("out of range: " + quoted(original));
  if (ec != std::errc()) throw InputError("not a number: " + quoted(original));
  // Split the number into digits and decimal exponent, so a suffix becomes an exponent and the
  // result is the correctly rounded decimal ("100n" is exactly the double nearest 1e-7).
  std::string digits(first, ptr);
  long exponent = 0;
  if (const auto e = digits.find_first_of("eE"); e != std::string::npos) {
    // Held to +/-1e9 (strtol saturates at LONG_MAX): "0e9223372036854775807M" is 0, and adding the
    // prefix's exponent overflowed a long (found by fuzz_value under UBSan). Any exponent past
    // this reads as out of range or as 0 either way.
    exponent = std::clamp(std::strtol(digits.c_str() + e + 1, nullptr, 10), -1'000'000'000L, 1'000'000'000L);
    digits.resize(e);
  }
  std::string_view rest(ptr, static_cast<std::size_t>(last - ptr));
  // "47 nF", "4.7 kΩ": a BOM's space between the number and its suffix, when the unit follows
  // (a bare "1 k" stays an error: the space must introduce a unit).
  const bool spaced = !rest.empty() && rest.front() == ' ';
  while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
  if (spaced) {
    bool has_unit = unit_matches(rest, expected);
    for (const auto& p : prefixes)
      has_unit = has_unit || (rest.substr(0, p.text.size()) == p.text && unit_matches(rest.substr(p.text.size()), expected));
    if (!has_unit)
      throw InputError("cannot read " + quoted(original) +
                       (expected != Unit::none ? " as a value in " + std::string(unit_symbol(expected)) : std::string()) +
                       ": a space may only come before a unit, as in \"47 nF\" (or write the suffix without it, "
                       "as in \"47n\")");
  }
  bool prefixed = false;
  for (const auto& p : prefixes) {
    if (rest.substr(0, p.text.size()) != p.text) continue;
    std::string_view after = rest.substr(p.text.size());
    std::string rkm;
    // RKM notation: "4k7" = 4.7k (only after a plain integer).
    if (digits.find('.') == std::string::npos && std::string_view(first, static_cast<std::size_t>(ptr - first)).find_first_of("eE") == std::string_view::npos &&
        !after.empty() && after.front() >= '0' && after.front() <= '9') {
      std::size_t n = 0;
      while (n < after.size() && after[n] >= '0' && after[n] <= '9') ++n;
      rkm = ".";
      rkm += after.substr(0, n);
      after.remove_prefix(n);
    }
    // A prefix counts only when what follows it is empty or the expected unit.
    if (after.empty() || unit_matches(after, expected)) {
      digits += rkm;
      exponent += std::lround(std::log10(p.scale));
      prefixed = true;
      rest = {};
      break;
    }
  }
  if (!rest.empty() && !prefixed) {
    if (expected == Unit::none || !unit_matches(rest, expected)) {
      std::string msg = "cannot read " + quoted(original);
      if (expected != Unit::none) msg += " as a value in " + std::string(unit_symbol(expected));
      throw InputError(msg + " (use a number with an optional suffix f p n u m k M Meg G T)");
    }
  }
  const std::string normal = digits + "e" + std::to_string(exponent);
  double value = 0.0;
  auto res = parse_double(normal.data(), normal.data() + normal.size(), value);
  if (res.ec == std::errc::result_out_of_range || !std::isfinite(value))
    throw InputError("out of range: " + quoted(original));
  if (res.ec != std::errc() || res.ptr != normal.data() + normal.size())
    throw InputError("not a number: " + quoted(original));
  return value;
}

std::string format_shortest(double value) {
  std::string s;
  append_shortest(s, value);
  return s;
}

std::string format_engineering(double value, Unit unit, int digits) {
  static constexpr std::array<std::pair<double, const char*>, 9> table{{{1e12, "T"},
                                                                      {1e9, "G"},
                                                                      {1e6, "M"},
                                                                      {1e3, "k"},
                                                                      {1.0, ""},
                                                                      {1e-3, "m"},
                                                                      {1e-6, "u"},
                                                                      {1e-9, "n"},
                                                                      {1e-12, "p"}}};
  std::string sym(unit_symbol(unit));
  if (unit == Unit::ohm) sym = "ohm";
  if (!std::isfinite(value)) return std::to_string(value);
  // The prefix follows the value as rounded to `digits`, so that 0.999994 ohm is "1 ohm", not
  // "1000 mohm" (nor "1e+03 mohm" at 3 digits).
  char rounded[64];
  std::snprintf(rounded, sizeof rounded, "%.*e", std::max(digits, 1) - 1, std::fabs(value));
  const double mag = std::strtod(rounded, nullptr);
  double scale = 1.0;
  const char* pre = "";
  // Past the table's ends (below 1 f, from 1000 T) a prefix would read as nonsense ("3.24e-278
  // fohm"): such a value is printed in plain exponent form with the bare unit.
  if (mag >= 1e-15 * (1.0 - 1e-12) && mag < 1e15 * (1.0 - 1e-12)) {
    scale = 1e-15;
    pre = "f";
    for (const auto& [s, p] : table) {
      if (mag >= s * (1.0 - 1e-12)) {
        scale = s;
        pre = p;
        break;
      }
    }
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, value / scale);
  std::string out(buf);
  out += " ";
  out += pre;
  out += sym;
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

}  // namespace gyrochain
