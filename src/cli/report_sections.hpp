// The design-review sections of `gyrochain report`'s HTML, each presenting what the library
// computed (src/report.cpp): the bill of materials, the ADC budget and the
// requirements table.
#pragma once

#include <string>
#include <vector>

#include "gyrochain/adc_budget.hpp"
#include "gyrochain/bom.hpp"
#include "gyrochain/requirements.hpp"

namespace gyrochain::cli {

/// Text with &, <, > and " escaped for HTML.
std::string html_escape(const std::string& s);

/// The bill of materials as an HTML section: ref, kind, value, tolerance, series, role.
std::string bom_html(const std::vector<BomLine>& bom);

/// The ADC budget as an HTML section, naming the node the ADC samples.
std::string adc_html(const AdcBudget& budget);

/// The requirements table (the rows `gyrochain design` prints) with pass/fail and the yield.
std::string requirements_html(const Requirements& req, const RequirementsCheck& check);

}  // namespace gyrochain::cli
