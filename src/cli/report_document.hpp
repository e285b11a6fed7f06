// The two documents of `gyrochain report`: report.json (every number, at full precision) and
// report.html (the tables, the review sections and the figures' HTML), from the report's data.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gyrochain/design.hpp"
#include "gyrochain/report.hpp"
#include "report_figures.hpp"

namespace gyrochain::cli {

/// report.json: the sections of the CLI's JSON (info, response, step, bill of materials, ADC,
/// requirements, calibration, Allan, tolerance), the figures' files and the notes, with the time
/// it was generated.
nlohmann::json report_json(const Design& design, const Report& report, const ReportOutput& out);

/// report.html: the chain, the review sections, the calibration tables, `figures` (the HTML of
/// render_report_figures) and `notes`.
std::string report_html(const Design& design, const Report& report, const std::string& figures,
                        const std::vector<std::string>& notes);

}  // namespace gyrochain::cli
