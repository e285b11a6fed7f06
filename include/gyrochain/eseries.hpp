// IEC 60063 preferred-number series (E6 to E192): tables and look-up across decades.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gyrochain {

/// The IEC 60063 series of preferred values.
enum class ESeries { e6, e12, e24, e48, e96, e192 };

/// "E6", "E12", ... "E192".
const char* to_string(ESeries series);

/// Parse "E12" (case-insensitive, "e12" too).
/// @throws InputError (message without context: the caller names the option) for any other
///         text, listing the allowed names.
ESeries parse_eseries(std::string_view name);

/// The series' mantissas in one decade as integers: two digits for E6 to E24 (10 ... 91), three
/// for E48 to E192 (100 ... 988). These are the standard tables: E6 to E24 keep their historical
/// values (27, 33, 47, ...) that are not the rounded geometric series (docs/theory.md Eq. 7.1).
std::span<const int> eseries_mantissas(ESeries series);

/// Every value of the series in one decade, [1, 10).
std::vector<double> eseries_decade(ESeries series);

/// The series values either side of a value: below <= value <= above, equal when the value is
/// itself in the series (to 1e-9 relative).
struct ESeriesBracket {
  double below = 0.0;
  double above = 0.0;
};

/// Bracket a positive finite value in the series, across decades (4.9k in E12 -> 4.7k, 5.6k).
/// @throws InputError when value is not positive and finite.
ESeriesBracket eseries_bracket(double value, ESeries series);

/// The series value nearest to `value` in ratio (log distance, Eq. 7.2); ties go up.
/// @throws InputError when value is not positive and finite.
double eseries_nearest(double value, ESeries series);

}  // namespace gyrochain
