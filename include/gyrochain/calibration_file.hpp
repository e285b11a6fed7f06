// The calibration file: the JSON that `gyrochain calibrate --out` writes and `range --calibration` reads.
#pragma once

#include <optional>
#include <string>

#include "gyrochain/calibrate.hpp"
#include "gyrochain/temp_calibration.hpp"

namespace gyrochain {

/// Every figure of a calibration as the JSON text of the calibration file (two-space indent,
/// keys sorted, a final newline; numbers as shortest round-trip text), the format of
/// docs/calibration.md.
std::string calibration_file_json(const Calibration& calibration);

/// What a temperature column holds: degrees C, or the part's TEMP output in volts (converted
/// through Eq. 1.15).
enum class TemperatureColumn { celsius, temp_volts };

/// The calibration file's optional "temperature" section: a fit of null and sensitivity against
/// the sensor temperature, and the column it was read from.
struct TemperatureSection {
  TempCalibration fit;
  TemperatureColumn kind = TemperatureColumn::celsius;  ///< what the column holds
  std::string column;  ///< the column's name in the readings or log
};

/// The section's "source": "column X (deg C)" or "column X (TEMP, V) through Eq. 1.15".
std::string temperature_source(const TemperatureSection& section);

/// As calibration_file_json, with the "temperature" section when `temperature` is given
/// (docs/calibration.md, "Temperature").
std::string calibration_file_json(const Calibration& calibration, const std::optional<TemperatureSection>& temperature);

/// The figures of a measured calibration (the calibration file) that a range change scales.
struct CalibrationSummary {
  std::string file;                           ///< the file it was read from
  double null_v = 0.0;                        ///< null used by the fit (V)
  double mean_sensitivity_mv_per_dps = 0.0;   ///< k (paper Eq. 3, Eq. 5.4)
  double slope_dps_per_v = 0.0;               ///< a in omega = a V + b (paper Eq. 4, Eq. 5.5)
  double intercept_dps = 0.0;                 ///< b (deg/s)
  std::optional<double> slope_stderr_dps_per_v;  ///< se(a) (deg/s per V, Eq. 5.7); absent in the file: none
};

/// Read a calibration file written by calibration_file_json (`gyrochain calibrate --out`).
/// Unknown keys are allowed (it is a tool output); the keys used are required.
/// @throws InputError naming the file and JSON pointer of a missing or bad value.
CalibrationSummary load_calibration_summary(const std::string& path);

/// load_calibration_summary on the text of such a file, its messages naming `origin`.
/// @throws InputError as load_calibration_summary.
CalibrationSummary parse_calibration_summary(const std::string& text, const std::string& origin);

}  // namespace gyrochain
