// The presentation layer: the JSON objects of the analyses, one builder each, shared by the CLI's
// --json (src/cli/cmd_*.cpp), `gyrochain report` and the page's bindings (src/web/bindings.cpp).
// Core and nlohmann only: no CLI11, no file I/O, so it builds for the page too.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gyrochain/adc_budget.hpp"
#include "gyrochain/allan.hpp"
#include "gyrochain/allan_record.hpp"
#include "gyrochain/bias_correlation.hpp"
#include "gyrochain/bom.hpp"
#include "gyrochain/chain.hpp"
#include "gyrochain/calibrate.hpp"
#include "gyrochain/chain_range.hpp"
#include "gyrochain/design.hpp"
#include "gyrochain/designer.hpp"
#include "gyrochain/error_budget.hpp"
#include "gyrochain/eseries.hpp"
#include "gyrochain/rate_conversion.hpp"
#include "gyrochain/requirements.hpp"
#include "gyrochain/simulate.hpp"
#include "gyrochain/step.hpp"
#include "gyrochain/synthesis.hpp"
#include "gyrochain/tolerance.hpp"
#include "gyrochain/transfer.hpp"

namespace gyrochain::present {

/// null for an empty optional.
inline nlohmann::json nullable(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

/// What sets one side of the chain's range (info's "range_limit_min"/"range_limit_max"); null
/// when nothing limits that side.
nlohmann::json limit_json(const NodeLimit& limit);

/// The ADC budget of the chain, or nullopt: for a design without an ADC (why_not "") or when the
/// budget cannot be computed (why_not "no ADC budget: ...", a warning of info).
std::optional<AdcBudget> adc_budget_of(const Chain& chain, const ChainSummary& summary, std::string& why_not);

/// info's "adc" object.
nlohmann::json adc_json(const AdcBudget& budget);

/// The error budget at the ADC node (Eqs. 10.3-10.8) of the chain, for a design with an ADC, its
/// scale factor taken at the larger side of the usable range (the chain's range within the part's
/// rated range, Eq. 1.16), drifts over -40 to 85 C; nullopt
/// without an ADC (why_not "") or when it cannot be computed (why_not "no error budget: ...").
std::optional<ErrorBudget> error_budget_of(const Chain& chain, const ChainSummary& summary, std::string& why_not);

/// The error budget of a synthesized design: error_budget_of on the synthesis's one chain and the
/// summary its check read, so the same budget as info's on the design file it writes (the scale
/// factor at the usable range's larger side, not the requested range's); nullopt (why_not "") for
/// a synthesis without a chain.
std::optional<ErrorBudget> design_error_budget(const Synthesis& synthesis, std::string& why_not);

/// info's and design's "error_budget" object.
nlohmann::json error_budget_json(const ErrorBudget& budget);

/// "the totals exclude the figures not given: NAME, ..." (empty when every figure is given).
std::string error_budget_excluded_text(const ErrorBudget& budget);

/// The budget as text lines (info, design), each line starting with `indent`.
std::string error_budget_text(const ErrorBudget& budget, const std::string& indent = "");

/// `gyrochain info --json` of the chain (its design, ADC and error budgets) and its summary.
nlohmann::json info_json(const Chain& chain, const ChainSummary& summary);

/// `gyrochain response --json`.
nlohmann::json response_json(const Design& design, const std::vector<ResponsePoint>& points);

/// `gyrochain step --json`.
nlohmann::json step_json(const Design& design, const StepComparison& step);

/// `gyrochain tolerance --json` (without the CLI's "elapsed_s").
nlohmann::json tolerance_json(const Design& design, const ToleranceOptions& options,
                              const ToleranceResult& result);

/// `gyrochain cout --json`.
nlohmann::json cout_json(const Design& design, ESeries series, const CoutDesign& result);

/// `gyrochain rnull --json`.
nlohmann::json rnull_json(const Design& design, const RnullDesign& result);

/// `gyrochain range --json`; the request gives the REXT tolerance and the calibration file.
nlohmann::json range_json(const Design& design, const RangeRequest& request, const RangeDesign& result);

/// The requirements table's rows (`gyrochain design --json`'s and report.json's "requirements").
nlohmann::json requirements_rows_json(const RequirementsCheck& check);

/// The Monte Carlo yield of a requirements check, with its interval, target, trials and seed.
nlohmann::json yield_json(const Requirements& req, const RequirementsCheck& check);

/// report.json's "requirements": the file, the rows, the yield and the overall pass.
nlohmann::json requirements_json(const Requirements& req, const RequirementsCheck& check);

/// The bill of materials (`gyrochain design --json`'s and report.json's "bill_of_materials").
nlohmann::json bom_json(const std::vector<BomLine>& bom);

/// `gyrochain design --json`: the synthesis of `req` (choices, requirements table, yield, BOM,
/// warnings); `design_file` is the --out path, null when empty.
nlohmann::json synthesis_json(const Requirements& req, const Synthesis& synthesis, const std::vector<BomLine>& bom,
                              const std::string& design_file);

/// `gyrochain calibrate --json` without --log or a temperature fit: the calibration file's object
/// (calibration_file_json), which the report embeds too.
nlohmann::json calibration_json(const Calibration& calibration);

/// The analysis part of `gyrochain allan --json` (and report.json's "allan"): the curve, the
/// noise terms with their intervals; `column` names the data column.
nlohmann::json allan_json(const AllanResult& allan, const std::string& column);

/// allan --json's "conversion": how the column became deg/s (Eq. 6.10); `design` and
/// `calibration` name the files it used (empty: null).
nlohmann::json conversion_json(const RateConversion& conversion, const std::string& design,
                               const std::string& calibration);

/// allan --json's "bias_correlation": the Gauss-Markov fit of Eq. 6.20 (T_c with its interval).
nlohmann::json bias_correlation_json(const BiasCorrelation& correlation);

/// `gyrochain allan --json` of a record: allan_json with the file (empty: null), where the
/// sample rate came from (fs_source_words: "given", never a flag), the time column, the conversion and the response's
/// design file (empty: null), and the bias correlation time fitted to the record (Eq. 6.20).
nlohmann::json allan_record_json(const AllanRecord& record, const std::string& file, const std::string& column,
                                 nlohmann::json conversion, const std::string& response_file);

/// `gyrochain allan --json` of an EuRoC or Kalibr log: "file", "format", "axes" (each axis's
/// allan_record_json with its "axis"), and "worst" and "mean" of N, B and K over the axes.
nlohmann::json imu_allan_json(const ImuAllan& allan, const std::string& file, const std::string& response_file);

/// `gyrochain simulate --json`: the run's summary (design, profile, samples, rate, method, seed,
/// clipping, ADC counts, self-test, reading groups, warnings).
nlohmann::json simulate_json(const Design& design, const Profile& profile, const SimulationResult& result);

}  // namespace gyrochain::present
