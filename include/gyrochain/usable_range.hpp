// The usable range's reach and the limit that sets each side (docs/theory.md Eq. 1.16): the
// chain's swing range (Eq. 8.2) within the part's rated range, as info, range, the report and
// the exports state it.
#pragma once

#include <string>

#include "gyrochain/chain_range.hpp"
#include "gyrochain/design.hpp"

namespace gyrochain {

/// The usable range's smaller side: its size (deg/s, >= 0 when the range holds 0) and whether it
/// is the upper side (a tie is the upper). The full scale each side a design reaches.
struct UsableReach {
  double dps = 0.0;
  bool upper = true;
};
UsableReach usable_reach(const RatedRange& r) noexcept;

/// What sets one side of the usable range (upper or lower): "the <model>'s rated range +/-R
/// deg/s" when the rating is the smaller, else the swing's binding limit (limit_name, e.g.
/// "RATEOUT swing", "ADC input span"). `swing` is the range `r` was made from.
std::string usable_limit_text(const RatedRange& r, const ChainRange& swing, const Part& part, bool upper);

}  // namespace gyrochain
