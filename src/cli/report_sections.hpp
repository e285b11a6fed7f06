// The design-review sections of `gyrochain report`'s HTML, each presenting what the library
// computed (src/report.cpp): the bill of materials, the ADC budget, the
// requirements table, the self-test limits and the tolerance contributions.
#pragma once

#include <string>
#include <vector>

#include "gyrochain/adc_budget.hpp"
#include "gyrochain/allan.hpp"
#include "gyrochain/bom.hpp"
#include "gyrochain/requirements.hpp"
#include "gyrochain/self_test.hpp"
#include "gyrochain/tolerance.hpp"

namespace gyrochain::cli {

/// Text with &, <, > and " escaped for HTML.
std::string html_escape(const std::string& s);

/// The bill of materials as an HTML section: ref, kind, value, tolerance, series, role.
std::string bom_html(const std::vector<BomLine>& bom);

/// The ADC budget as an HTML section, naming the node the ADC samples.
std::string adc_html(const AdcBudget& budget);

/// The requirements table (the rows `gyrochain design` prints) with pass/fail and the yield.
std::string requirements_html(const Requirements& req, const RequirementsCheck& check);

/// The production-test limits of the self-test (Eq. 1.14): the ST1 and ST2 shift at the output
/// node, min / typ / max in the sheet's columns, after REXT and the stages (ChainSummary::self_test).
std::string self_test_html(const SelfTestShift& shift);

/// The tolerance contributions (Eq. 7.17) as an HTML section: each varied part's signed one-sigma
/// contribution to each figure's spread with its share of the linear variance, then the linear
/// std and the trials' std.
std::string tolerance_html(const ToleranceResult& result);

/// The Allan deviation per tau as an HTML section: tau, ADEV, its interval and edf, the noise type
/// identified there (alpha, its name and IEEE 952 term, the method: Eq. 6.14, 6.15), the fitted
/// model's largest term and the note where they disagree. `unit` is the deviation's.
std::string allan_points_html(const AllanResult& result, const std::string& unit);

/// The contributions as CSV: parameter, each figure's sigma (figure units, tolerance_figure_names
/// order), then each figure's share (%).
std::string contributions_csv(const ToleranceResult& result);

/// The gnuplot commands, after the header, of the contributions' bar chart: one panel per figure,
/// a bar per part, its share (%), from the CSV named csv_name.
std::string contributions_gp(const ToleranceResult& result, const std::string& csv_name);

}  // namespace gyrochain::cli
