// The self-test model (ST1, ST2 pins): the shift it gives at a node and the rate it is worth as
// a simulation input (docs/theory.md Eq. 1.14; the formula itself is in closed_form.hpp).
#pragma once

#include <optional>
#include <string>

#include "gyrochain/design.hpp"
#include "gyrochain/profile.hpp"

namespace gyrochain {

/// One column of a datasheet figure (Spread).
enum class SpreadColumn { min, typ, max };

/// "min", "typ" or "max".
const char* to_string(SpreadColumn column);

/// The column named "min", "typ" or "max". @throws InputError("self_test_column", ...) otherwise.
SpreadColumn parse_spread_column(const std::string& text);

/// The predicted ST1/ST2 shift at a node of the chain, min/typ/max in the sheet's columns: the
/// limits a production test of the board should use (Eq. 1.14).
struct SelfTestShift {
  std::string node;    ///< the node the shift is at (the design's output)
  Spread st1_v;        ///< shift with ST1 asserted (V)
  Spread st2_v;        ///< shift with ST2 asserted (V)
  std::string source;  ///< the part's self-test citation
};

/// The shift at `node`, of DC gain node_gain_v_per_dps (V/(deg/s)) from rate, for each column of
/// the part's self-test figures (Eq. 1.14); none for a part without self-test figures.
std::optional<SelfTestShift> self_test_at(const Part& part, const std::string& node, double node_gain_v_per_dps);

/// The rate (deg/s) the asserted pin is worth in `column` (Eq. 1.14: ST / S0), the input the
/// simulator adds while the profile asserts it; 0 for SelfTestPin::none.
/// @throws InputError("self_test", ...) when the pin is asserted and the part has no self-test
///         figures or the column is blank for that pin.
double self_test_rate_dps(const Part& part, SelfTestPin pin, SpreadColumn column);

/// The equivalent rate of each pin a profile asserts (Eq. 1.14), in one column of the part's
/// figures: what the simulator and the SPICE PWL export add to the rate input.
struct SelfTestRates {
  SpreadColumn column = SpreadColumn::typ;  ///< the part's column the rates are from
  std::optional<double> st1_dps, st2_dps;   ///< ST/S0 of each pin the profile asserts (deg/s)
  /// The rate added while `pin` is asserted (deg/s): 0 for none or a pin the profile never asserts.
  double rate_dps(SelfTestPin pin) const;
};

/// The rates of the pins `profile` asserts; none when it asserts no pin.
/// @throws InputError "PROFILE: /segments/N/self_test: ..." (PROFILE the profile's name) for the
///         first segment whose pin the part has no figure for in `column`.
std::optional<SelfTestRates> self_test_rates(const Part& part, const Profile& profile, SpreadColumn column);

}  // namespace gyrochain
