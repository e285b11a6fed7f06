// The part's rated range beside the chain's swing range, and the self-test shift at the output
// (docs/theory.md Eqs. 1.14, 1.16) as text lines, shared by info, range and rnull; their JSON is
// in src/present/rated_json.hpp.
#pragma once

#include <string>

#include <fmt/core.h>
#include "gyrochain/chain_range.hpp"
#include "gyrochain/closed_form.hpp"
#include "gyrochain/design.hpp"
#include "present/rated_json.hpp"

namespace gyrochain::cli {

inline std::string span_text(double lo, double hi) {
  if (std::abs(lo + hi) < 1e-6 * std::abs(hi)) return fmt::format("+/-{:.4g} deg/s", hi);
  return fmt::format("{:.4g} to {:+.4g} deg/s", lo, hi);
}

/// "rated ... / swing ... / usable ..." lines, `label` padded to `width`; with_swing false: no
/// swing line (info prints the swing above them, with what limits each side).
inline std::string rated_lines(const RatedRange& r, int width, bool with_swing = true) {
  std::string out;
  std::string rated = fmt::format("+/-{:.4g} deg/s", r.rated_dps);
  if (r.rated_typ_dps) rated += fmt::format(" (typ +/-{:.4g})", *r.rated_typ_dps);
  if (r.multiplier != 1.0) rated += fmt::format(", x{:.4g} by REXT", r.multiplier);
  if (r.capped) rated += " (capped at the part's rate_limit_dps)";
  out += fmt::format("{:<{}}{}\n", "rated", width, rated);
  if (with_swing)
    out += fmt::format("{:<{}}{} (output swing or ADC span)\n", "swing", width, span_text(r.swing_min_dps, r.swing_max_dps));
  out += fmt::format("{:<{}}{} (the smaller of the two)\n", "usable", width, span_text(r.usable_min_dps, r.usable_max_dps));
  return out;
}

inline std::string spread_mv(const Spread& s) {
  auto one = [](const std::optional<double>& x) { return x ? fmt::format("{:+.4g}", *x * 1e3) : std::string("-"); };
  return fmt::format("{} / {} / {} mV", one(s.min), one(s.typ), one(s.max));
}

/// The self-test lines (min / typ / max, in the sheet's columns), or "" for a part without.
inline std::string self_test_lines(const std::optional<SelfTestShift>& t, int width) {
  if (!t) return "";
  std::string out = fmt::format("{:<{}}shift at node {} (min / typ / max, Eq. 1.14)\n", "self-test", width, t->node);
  out += fmt::format("{:<{}}{}\n", "  ST1", width, spread_mv(t->st1_v));
  out += fmt::format("{:<{}}{}\n", "  ST2", width, spread_mv(t->st2_v));
  return out;
}

}  // namespace gyrochain::cli
