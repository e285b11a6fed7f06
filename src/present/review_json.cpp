// The design-review JSON shared by `gyrochain design --json` (the CLI and the page's `design`)
// and `gyrochain report`'s report.json.
#include "json_out.hpp"

namespace gyrochain::present {

nlohmann::json requirements_rows_json(const RequirementsCheck& check) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : check.rows)
    rows.push_back({{"key", to_string(r.key)}, {"requirement", r.requirement}, {"target", r.target}, {"achieved", r.achieved},
                    {"margin", r.margin}, {"pass", r.pass}});
  return rows;
}

nlohmann::json yield_json(const Requirements& req, const RequirementsCheck& check) {
  return {{"percent", check.yield_percent},
          {"low_percent", check.yield_low_percent},
          {"high_percent", check.yield_high_percent},
          {"target_percent", req.yield_target_percent},
          {"trials", check.yield_trials},
          {"seed", check.yield_seed}};
}

nlohmann::json requirements_json(const Requirements& req, const RequirementsCheck& check) {
  return {{"file", req.file}, {"rows", requirements_rows_json(check)}, {"yield", yield_json(req, check)},
          {"pass", check.pass}};
}

nlohmann::json bom_json(const std::vector<BomLine>& bom) {
  nlohmann::json lines = nlohmann::json::array();
  for (const auto& b : bom) {
    lines.push_back({{"ref", b.ref}, {"kind", to_string(b.kind)}, {"value", b.value}, {"value_text", b.value_text},
                     {"tolerance_percent", b.tolerance_given ? nlohmann::json(b.tolerance * 100.0) : nlohmann::json(nullptr)},
                     {"series", series_name(b)}, {"role", b.role},
                     {"mpn", b.mpn.empty() ? nlohmann::json(nullptr) : nlohmann::json(b.mpn)}});
    if (b.dielectric) {
      lines.back()["dielectric"] = to_string(*b.dielectric);
      lines.back()["voltage_rating_v"] = b.voltage_rating_v;
      lines.back()["voltage_rating_text"] = b.voltage_text;  // the rating with its reason, as every listing words it
    }
  }
  return lines;
}

namespace {

// The op-amp of the synthesized stages (one part for all, Eq. 10.2) with the figures they take
// (Eq. 10.1); null when the design has none.
nlohmann::json opamp_json(const Design& d) {
  for (const StageElement& e : d.stages)
    if (e.kind == StageKind::opamp)
      return {{"mpn", e.model.empty() ? nlohmann::json(nullptr) : nlohmann::json(e.model)},
              {"open_loop_gain", e.gain}, {"gbw_hz", e.gbw_hz}};
  return nullptr;
}

nlohmann::json budget_json(const Synthesis& s) {
  std::string why_not;
  const auto b = design_error_budget(s, why_not);
  if (b) return error_budget_json(*b);
  return why_not.empty() ? nlohmann::json(nullptr) : nlohmann::json({{"error", why_not}});
}

}  // namespace

nlohmann::json synthesis_json(const Requirements& req, const Synthesis& s, const std::vector<BomLine>& bom,
                              const std::string& design_file) {
  nlohmann::json choices = nlohmann::json::array();
  for (const auto& c : s.choices) choices.push_back({{"part", to_string(c.part)}, {"choice", c.choice}, {"reason", c.reason}});
  std::vector<std::string> warnings = s.warnings;
  warnings.insert(warnings.end(), s.check.warnings.begin(), s.check.warnings.end());
  return {{"requirements_file", req.file},
          {"design", s.design.name},
          {"output_node", s.design.output},
          {"opamp", opamp_json(s.design)},
          {"error_budget", budget_json(s)},  // Eqs. 10.3-10.8
          {"design_file", design_file.empty() ? nlohmann::json(nullptr) : nlohmann::json(design_file)},
          {"choices", choices},
          {"requirements", requirements_rows_json(s.check)},
          {"yield", yield_json(req, s.check)},
          {"pass", s.check.pass},
          {"bill_of_materials", bom_json(bom)},
          {"warnings", warnings}};
}

}  // namespace gyrochain::present
