// The Allan analysis of a recorded column: read it from a CSV, settle its sample rate, convert it
// to rate and take its Allan deviation. `gyrochain allan` and `gyrochain report --allan-data`
// both run it, so the same file gives the same numbers.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "gyrochain/allan.hpp"
#include "gyrochain/imu_log.hpp"
#include "gyrochain/rate_conversion.hpp"

namespace gyrochain {

class Chain;          // chain.hpp
struct ChainSummary;  // transfer.hpp

/// What to analyse: a column of a CSV file with a header row, and how it becomes a rate.
struct AllanRecordRequest {
  std::string path;    ///< CSV file (read_rate_record), or the name of `text` in messages
  /// The file's contents when the caller holds them (the page's log): read as the file `path`
  /// would be (parse_rate_record, parse_imu_log), and nothing is read from disk; nullopt: read path.
  std::optional<std::string_view> text;
  std::string column;  ///< column holding the samples
  /// Time column (s) that gives or checks the sample rate; empty: "time_s" when the file has it.
  std::string time_column;
  /// Sample rate (Hz); 0: from the time column. Given with a time column, the two must agree
  /// to 1 % (a logger's clock is off by a few 100 ppm; a wrong rate by far more).
  double sample_rate_hz = 0.0;
  RateConversion conversion;  ///< column to deg/s (Eq. 6.10)
  AllanResponse response;     ///< poles of the chain the record went through (Eq. 6.12); none: empty
  int per_decade = 0;         ///< tau points per decade; 0: octaves (or `taus`)
  AllanTaus taus;             ///< the tau grid, when not octaves; per_decade must then be 0
  unsigned threads = 0;       ///< threads of allan_deviation's long passes; 0: allan_default_threads
};

/// Where an Allan record's sample rate came from (Eq. 6.11).
enum class FsSource {
  given,          ///< the caller's (AllanRecordRequest::sample_rate_hz); the record has no time column
  given_checked,  ///< the caller's, checked against the record's time column to 1 %
  time_column,    ///< the time column's
};

/// The analysis and where its sample rate came from.
struct AllanRecord {
  AllanResult result;                    ///< allan_deviation of the converted column
  double sample_rate_hz = 0.0;           ///< the rate used (Hz)
  FsSource fs_source = FsSource::given;  ///< where sample_rate_hz came from
  std::string time_column;               ///< the time column read; empty when the file has none
  std::optional<double> fs_from_time_hz; ///< the rate the time column gives (Eq. 6.11)
};

/// Where a rate came from in words naming no front end's flag: "given", "given, checked
/// against the time column X" or "time column X" (allan --json's and report.json's fs_source).
inline std::string fs_source_words(FsSource source, const std::string& time_column) {
  switch (source) {
    case FsSource::given: return "given";
    case FsSource::given_checked: return "given, checked against the time column " + time_column;
    case FsSource::time_column: break;
  }
  return "time column " + time_column;
}

/// fs_source_words of `r`'s source and time column.
inline std::string fs_source_words(const AllanRecord& r) { return fs_source_words(r.fs_source, r.time_column); }

/// Read request.column of request.path, settle the sample rate (Eq. 6.11), convert the samples
/// to deg/s (Eq. 6.10) and take their overlapping Allan deviation with the response's fit limit
/// (Eq. 6.12).
/// @throws InputError naming the file, line and column of a malformed value (NaN included), a
///         missing column or a bad time stamp (read_rate_record); naming the file when the
///         column has fewer than 3 samples; InputError("sample_rate_hz", ...) when no rate is
///         given and the file has no time column, when the given rate is not positive, or when
///         it differs from the time column's by more than 1 %; ("per_decade", ...) outside 0 to
///         1000; ("taus", ...) as allan_grid; whatever allan_deviation throws.
AllanRecord allan_of_record(const AllanRecordRequest& request);

/// How a record taken at a design's output node is set up for allan_of_record (Eq. 6.10, 6.12):
/// `request.conversion` turns its volts into rate by `volts` (a calibration's, volts_by_calibration),
/// and with `codes` the codes of the design's ADC (simulation.adc) into those volts first
/// (codes_through_adc); `request.response` holds the chain's poles, which limit the fit at short tau.
/// `gyrochain allan --design`, `report --allan-data` and the page's Allan panel all set up here.
/// @throws InputError("codes") naming the design's file when `codes` and the design has no ADC.
void set_up_by_design(AllanRecordRequest& request, const Chain& chain, const RateConversion& volts, bool codes);

/// The same with the volts by the design itself: rate = (v − null)/S with the chain's `summary`
/// (summarize(chain); volts_by_design).
/// @throws as above; InputError("sensitivity_v_per_dps") as volts_by_design.
void set_up_by_design(AllanRecordRequest& request, const Chain& chain, const ChainSummary& summary, bool codes);

/// One gyro axis of an IMU log and its analysis.
struct ImuAxisAllan {
  GyroAxis axis = GyroAxis::x;
  std::string column;   ///< the log's column
  AllanRecord record;   ///< its analysis; record.time_column is the log's time column
};

/// A noise term over the axes of an IMU log: the worst (largest) and the mean of the axes that
/// identify it, and how many do; empty values when none does.
struct ImuTermSummary {
  std::optional<double> worst;
  std::optional<double> mean;
  std::size_t axes = 0;
};

/// Every gyro axis of an EuRoC or Kalibr log analysed, with N, B and K over the axes.
struct ImuAllan {
  ImuLogFormat format = ImuLogFormat::euroc;
  std::vector<ImuAxisAllan> axes;
  ImuTermSummary arw;               ///< N (deg/s/sqrt(s))
  ImuTermSummary bias_instability;  ///< B (deg/s)
  ImuTermSummary rrw;               ///< K (deg/s/sqrt(s), sigma = K sqrt(tau/3))
};

/// The Allan analysis of each gyro axis of the IMU log request.path (read_imu_log: rad/s to
/// deg/s), or of the one axis request.column names ("x" or the log's column name; empty: all),
/// at the rate of its time stamps or the given one checked against them to 1 % (Eq. 6.11).
/// Each axis is analysed on request's tau grid (per_decade or taus) and threads.
/// request.conversion must be none (the log's unit is rad/s) and request.time_column empty.
/// @throws InputError as read_imu_log; ("sample_rate_hz", ...) as allan_of_record; ("column", ...)
///         naming the axes there are; whatever allan_deviation throws.
ImuAllan allan_of_imu_log(const AllanRecordRequest& request);

}  // namespace gyrochain
