// Continuous rate-table logs: a log's constant-rate plateaus and the readings cut from them, so
// that a whole rate-table run (time, rate, output) can be calibrated without cutting it by hand.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gyrochain/design.hpp"
#include "gyrochain/readings.hpp"

namespace gyrochain {

/// A continuous log: one row per sample, times strictly increasing.
struct RateLog {
  std::string origin;             ///< file the log came from (for messages)
  std::vector<double> time_s;     ///< sample time (s)
  std::vector<double> rate_dps;   ///< the table's reference rate (deg/s)
  std::vector<double> output_v;   ///< the gyro's output, absolute (V)
  std::vector<double> temperature_c;  ///< the sensor's temperature (deg C); empty when the log has none
  std::vector<std::size_t> line;  ///< 1-based source line of each row
};

/// Names of the columns read_rate_log reads.
struct RateLogColumns {
  std::string time = "time_s";        ///< time column (s)
  std::string rate = "rate_ref_dps";  ///< reference rate column (deg/s)
  std::string voltage = "output_v";   ///< output voltage column (V)
  /// Temperature column in deg C; empty: none read.
  std::string temperature_c;
  /// Column of the part's TEMP output (V), converted to deg C with temp_output (Eq. 1.15); empty: none.
  std::string temp_v;
  /// The part's TEMP output figures, required with temp_v.
  std::optional<TempOutput> temp_output;
};

/// Read a log from a CSV file with a header row (`simulate --out` writes one).
/// With columns.temperature_c or columns.temp_v, the log's temperature_c is filled (a TEMP voltage
/// through Eq. 1.15 solved for T).
/// @throws InputError naming the file and line of a malformed value (NaN included), a missing
///         column, or a time that does not increase (a repeated or backward time stamp);
///         ("temperature_c") when both temperature columns are named, ("temp_v") when temp_v has no
///         temp_output to convert it with.
RateLog read_rate_log(const std::string& path, const RateLogColumns& columns = {});

/// The same from CSV text; `origin` names it in messages.
RateLog parse_rate_log(std::string_view text, const std::string& origin, const RateLogColumns& columns = {});

/// How a log is cut into readings (docs/theory.md Eq. 5.15).
struct PlateauCutOptions {
  double rate_tolerance_dps = 0.05;  ///< a plateau's samples stay within this of its first rate (deg/s)
  double settle_s = 0.0;             ///< dropped at the start of each plateau: the table's and the chain's settling (s)
  double interval_s = 30.0;          ///< one reading every interval (s), as in the paper
  double window_s = 0.0;             ///< each reading averages this long (s); 0 = the whole interval
};

/// One constant-rate plateau of a log.
struct LogPlateau {
  int group = 0;               ///< plateau number, 1-based, in time order (the readings' group label)
  double rate_dps = 0.0;       ///< mean reference rate over its readings (deg/s)
  double start_s = 0.0;        ///< first sample at this rate (s)
  double end_s = 0.0;          ///< last sample at this rate (s)
  std::size_t readings = 0;    ///< readings cut from it
  double mean_v = 0.0;         ///< mean of its readings' output (V)
  double std_v = 0.0;          ///< sample standard deviation of its readings' output (V); 0 with one reading
  std::optional<double> temperature_c;  ///< mean temperature of its readings (deg C), when the log has one
};

/// A log cut into plateaus and readings.
struct LogCut {
  std::vector<LogPlateau> plateaus;   ///< plateaus that gave at least one reading
  Readings readings;                  ///< their readings, labelled by plateau
  std::vector<std::string> warnings;
};

class Chain;

/// The settling dropped at each plateau's start when none is given: 5 times the chain's 2 %
/// settling time of a step (Eq. 5.15), as `calibrate --log` and `report --log` take it.
double default_log_settle_s(const Chain& chain);

/// Find the log's plateaus (runs whose reference rate stays within rate_tolerance_dps of the
/// run's first sample), drop settle_s at the start of each, and average a reading every
/// interval_s over window_s (Eq. 5.15). Transitions (ramps, steps) give runs too short for a
/// reading and are left out; a held run longer than the settling but too short for a reading
/// gets a warning.
/// @throws InputError ("rate_tolerance_dps", "settle_s", "interval_s", "window_s") for a bad
///         option, and naming the log when no plateau gives a reading.
LogCut cut_plateaus(const RateLog& log, const PlateauCutOptions& options);

/// The samples [first, last] of a log (0-based, inclusive): a plateau found by its caller.
struct SampleRun {
  std::size_t first = 0;
  std::size_t last = 0;
};

/// Cut readings from plateaus the caller found (in time order), as cut_plateaus cuts the runs it
/// finds by the reference rate (Eq. 5.15): the settling dropped, a reading every interval. The
/// IMU logs' plateaus, found in the gyro's own output (imu_log_plateaus.hpp), are cut here. A run
/// too short for a reading is left out of `plateaus` (with cut_plateaus' warning when it is held
/// longer than the settling); the caller says whether that is an error.
/// @throws InputError for a bad option (as cut_plateaus), ("runs") for a run outside the log.
LogCut cut_runs(const RateLog& log, const std::vector<SampleRun>& runs, const PlateauCutOptions& options);

}  // namespace gyrochain
