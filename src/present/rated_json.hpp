// The part's rated range and the self-test shift at the output as JSON (docs/theory.md
// Eqs. 1.14, 1.16): shared by info, range and rnull --json and the page.
#pragma once

#include <nlohmann/json.hpp>

#include "gyrochain/chain_range.hpp"
#include "gyrochain/closed_form.hpp"
#include "gyrochain/design.hpp"
#include "gyrochain/self_test.hpp"

namespace gyrochain::present {

inline nlohmann::json rated_opt_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

inline nlohmann::json rated_json(const RatedRange& r) {
  return {{"rated_dps", r.rated_dps},
          {"rated_typ_dps", rated_opt_json(r.rated_typ_dps)},
          {"multiplier", r.multiplier},
          {"capped_at_rate_limit", r.capped},
          {"swing_min_dps", r.swing_min_dps},
          {"swing_max_dps", r.swing_max_dps},
          {"usable_min_dps", r.usable_min_dps},
          {"usable_max_dps", r.usable_max_dps}};
}

inline nlohmann::json spread_json(const Spread& s) {
  return {{"min", rated_opt_json(s.min)}, {"typ", rated_opt_json(s.typ)}, {"max", rated_opt_json(s.max)}};
}

/// The library's self-test shift at the output node (Eq. 1.14), null for a part without figures.
inline nlohmann::json self_test_json(const std::optional<SelfTestShift>& t) {
  if (!t) return nullptr;
  return {{"st1_v", spread_json(t->st1_v)}, {"st2_v", spread_json(t->st2_v)}, {"source", t->source}};
}

}  // namespace gyrochain::present
