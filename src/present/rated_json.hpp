// The part's rated range and the self-test shift at the output as JSON (docs/theory.md
// Eqs. 1.14, 1.16): shared by info, range and rnull --json and the page.
#pragma once

#include <nlohmann/json.hpp>

#include "gyrochain/chain_range.hpp"
#include "gyrochain/closed_form.hpp"
#include "gyrochain/design.hpp"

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

/// The self-test shift at the output node of DC gain gain_v_per_dps (Eq. 1.14).
struct SelfTestAtOutput {
  Spread st1_v, st2_v;
};

inline SelfTestAtOutput self_test_at(const Part& p, double gain_v_per_dps) {
  return {self_test_shift(p.self_test->st1_v, p.sensitivity_v_per_dps, gain_v_per_dps),
          self_test_shift(p.self_test->st2_v, p.sensitivity_v_per_dps, gain_v_per_dps)};
}

inline nlohmann::json spread_json(const Spread& s) {
  return {{"min", rated_opt_json(s.min)}, {"typ", rated_opt_json(s.typ)}, {"max", rated_opt_json(s.max)}};
}

inline nlohmann::json self_test_json(const Part& p, double gain_v_per_dps) {
  if (!p.self_test) return nullptr;
  const SelfTestAtOutput t = self_test_at(p, gain_v_per_dps);
  return {{"st1_v", spread_json(t.st1_v)}, {"st2_v", spread_json(t.st2_v)}, {"source", p.self_test->source}};
}

}  // namespace gyrochain::present
