// The design-review JSON shared by `gyrochain design --json` and `gyrochain report`'s report.json.
#include "json_out.hpp"

namespace gyrochain::present {

nlohmann::json bom_json(const std::vector<BomLine>& bom) {
  nlohmann::json lines = nlohmann::json::array();
  for (const auto& b : bom)
    lines.push_back({{"ref", b.ref}, {"kind", b.kind}, {"value", b.value}, {"value_text", b.value_text},
                     {"tolerance_percent", b.tolerance * 100.0}, {"series", b.series}, {"role", b.role}});
  return lines;
}

}  // namespace gyrochain::present
