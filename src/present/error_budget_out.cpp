// The error budget at the ADC node as info's and design's JSON object and text table
// (docs/theory.md Eqs. 10.3-10.8).
#include <algorithm>
#include <cmath>

#include <fmt/core.h>

#include "json_out.hpp"

#include "gyrochain/chain.hpp"
#include "gyrochain/error.hpp"

namespace gyrochain::present {

std::optional<ErrorBudget> error_budget_of(const Chain& c, const ChainSummary& s, std::string& why_not) {
  why_not.clear();
  if (!c.design().simulation.adc) return std::nullopt;
  ErrorBudgetOptions o;
  // The larger side of the usable range (Eq. 1.16): the rate the board is rated to read, not the
  // swing's reach past the part's rating; for design as for info on the file it writes (one board,
  // one budget).
  o.full_scale_dps = std::max(std::fabs(s.rated.usable_min_dps), std::fabs(s.rated.usable_max_dps));
  try {
    return error_budget(c, s, o);
  } catch (const Error& e) {
    why_not = std::string("no error budget: ") + e.what();
    return std::nullopt;
  }
}

std::optional<ErrorBudget> design_error_budget(const Synthesis& s, std::string& why_not) {
  why_not.clear();
  if (!s.chain) return std::nullopt;
  return error_budget_of(*s.chain, s.check.summary, why_not);
}

nlohmann::json error_budget_json(const ErrorBudget& b) {
  nlohmann::json rows = nlohmann::json::array();
  // A figure not given: "dps" and "lsb" null (not 0), "not_given" naming the figure to add and
  // "note" saying so in the words the page shows.
  const auto value = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  for (const ErrorContributor& c : b.contributors) {
    nlohmann::json row = {{"name", c.name}, {"group", to_string(c.group)}, {"effect", to_string(c.effect)},
                          {"dps", value(c.dps)}, {"lsb", value(c.lsb)},
                          {"note", c.dps ? c.note : "not given: add " + c.not_given}};
    if (!c.dps) row["not_given"] = c.not_given;
    rows.push_back(row);
  }
  return {{"output_node", b.output_node},       {"lsb_dps", b.lsb_dps},
          {"full_scale_dps", b.full_scale_dps}, {"temp_min_c", b.temp_min_c},
          {"temp_max_c", b.temp_max_c},         {"contributors", rows},
          {"rss_dps", b.rss_dps},               {"rss_lsb", b.rss_lsb},
          {"worst_dps", b.worst_dps},           {"worst_lsb", b.worst_lsb},
          {"excluded", b.excluded()}};
}

std::string error_budget_excluded_text(const ErrorBudget& b) {
  std::string names;
  for (const std::string& n : b.excluded()) names += (names.empty() ? "" : ", ") + n;
  if (names.empty()) return "";
  return "the totals exclude the figures not given: " + names;
}

std::string error_budget_text(const ErrorBudget& b, const std::string& indent) {
  std::size_t w = 11;
  for (const ErrorContributor& c : b.contributors) w = std::max(w, c.name.size() + to_string(c.effect).size() + 3);
  std::string out = fmt::format("{}error budget at node {} (scale factor at {:g} deg/s, the usable range's larger side; drifts over {:g} to {:g} C; "
                                "Eqs. 10.3-10.8):\n",
                                indent, b.output_node, b.full_scale_dps, b.temp_min_c, b.temp_max_c);
  for (const ErrorContributor& c : b.contributors) {
    const std::string label = c.name + " (" + to_string(c.effect) + ")";
    if (c.dps)
      out += fmt::format("{}  {:<{}} {:>10.4g} deg/s {:>9.3g} LSB  {}\n", indent, label, w, *c.dps, *c.lsb, c.note);
    else
      out += fmt::format("{}  {:<{}} {:>30}  add {}\n", indent, label, w, "not given", c.not_given);
  }
  out += fmt::format("{}  {:<{}} {:>10.4g} deg/s {:>9.3g} LSB\n", indent, "RSS", w, b.rss_dps, b.rss_lsb);
  out += fmt::format("{}  {:<{}} {:>10.4g} deg/s {:>9.3g} LSB\n", indent, "worst case", w, b.worst_dps, b.worst_lsb);
  if (const std::string t = error_budget_excluded_text(b); !t.empty()) out += fmt::format("{}  ({})\n", indent, t);
  return out;
}

}  // namespace gyrochain::present
