// The hand-off files of a design (`gyrochain export`): a registry of formats, each a function from
// an ExportRequest to the file's text (docs/file-formats.md, "Export formats").
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gyrochain/calibration_file.hpp"
#include "gyrochain/design.hpp"
#include "gyrochain/temp_calibration.hpp"
#include "gyrochain/units.hpp"

namespace gyrochain {

/// The temperature fit of a calibration file (its "temperature" object, `calibrate
/// --temperature-column`): null(T) and S(T) as polynomials in dT = T - reference_c (Eq. 5.16).
/// Declared here, where its only reader is; read by load_calibration_temperature.
struct CalibrationTemperature {
  TempModel model = TempModel::linear;        ///< the fit's order (the file's "linear" or "quadratic")
  double reference_c = 25.0;                  ///< dT is measured from this (deg C)
  std::vector<double> null_v;                 ///< a0 (V), a1 (V/K), a2 (V/K^2)
  std::vector<double> sensitivity_v_per_dps;  ///< s0 (V/(deg/s)), s1 (per K), s2 (per K^2)
  double temperature_min_c = 0.0, temperature_max_c = 0.0;  ///< the span the fit saw (deg C)
};

/// The temperature fit of a calibration file written by `calibrate --temperature-column ... --out`,
/// or none when the file has no "temperature" object.
/// @throws InputError naming the file and JSON pointer of a missing or bad value.
std::optional<CalibrationTemperature> load_calibration_temperature(const std::string& path);

class Chain;

/// What an export format is given: the design's chain and where its figures come from.
struct ExportRequest {
  /// The design's chain (make_chain, with any --set changes applied), derived once by the caller:
  /// no format derives its own.
  const Chain& chain;
  std::string design_file;      ///< the design file's path as the user gave it (cited in the file)
  std::optional<CalibrationSummary> calibration;  ///< a measured calibration (`calibrate --out`), if given
  std::optional<CalibrationTemperature> calibration_temperature;  ///< its temperature fit, if it has one
  std::string allan_file;       ///< an Allan result file (`allan --json`), "" if none
  double inflate = 1.0;         ///< factor on noise figures (> 0); 1 = as measured or predicted
  /// User values for figures a format needs that the design lacks, NAME to VALUE text as typed
  /// (`--param NAME=VALUE`); only the names the format declares are accepted.
  std::map<std::string, std::string> params;
  std::string date;             ///< the date stamped into the file, ISO 8601 "YYYY-MM-DD"
  /// How the caller names allan_file and a params entry in the fix a refusal gives ("give
  /// allan_file with it identified, or param NAME=VALUE"; the CLI's "--allan FILE", "--param").
  std::string allan_file_words = "allan_file";
  std::string param_words = "param";

  /// The design, with any --set changes applied (the chain's).
  const Design& design() const;
};

/// A user value a format accepts (ExportRequest::params).
struct ExportParameter {
  std::string name;     ///< e.g. "update_rate_hz"
  std::string summary;  ///< one line: what it is, its unit and its default
};

/// One export format.
struct ExportFormat {
  std::string name;       ///< as given to --format, e.g. "bom-csv"
  std::string summary;    ///< one line for --list
  std::string extension;  ///< the file name's usual ending, e.g. ".csv"
  std::vector<ExportParameter> parameters;  ///< the params it reads; others are refused
  std::function<std::string(const ExportRequest&)> write;  ///< the file's text
};

/// Every format, in the order --list shows them.
const std::vector<ExportFormat>& export_formats();

/// The format called `name`.
/// @throws InputError("format", ...) naming the formats there are when none is called that.
const ExportFormat& export_format(const std::string& name);

/// The text of `format` for `request`, after checking the request: inflate finite and > 0, date
/// as YYYY-MM-DD, every param one the format declares.
/// @throws InputError("format" | "inflate" | "date" | "param", ...) for a bad request; whatever
///         the format throws (InputError naming the design's or the param's value at fault).
std::string export_text(const std::string& format, const ExportRequest& request);

/// A param's value parsed as a number of `unit` (engineering suffixes allowed), or none when the
/// user did not give it.
/// @throws InputError("param", "NAME=VALUE: what is wrong") for text that is not such a number.
std::optional<double> export_param_number(const ExportRequest& request, const std::string& name, Unit unit);

}  // namespace gyrochain
