// A rate-table run logged by an IMU (EuRoC, Kalibr): the plateaus found in one gyro axis's own
// output, given the rates of the table's schedule in order, and cut into readings as a
// rate-table log is (docs/theory.md Eqs. 5.15, 5.19; docs/calibration.md "IMU logs").
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "gyrochain/imu_log.hpp"
#include "gyrochain/rate_log.hpp"

namespace gyrochain {

/// How the steady segments of a gyro's output are found (Eq. 5.19).
struct OutputPlateauOptions {
  double block_s = 1.0;          ///< the output is averaged over consecutive blocks this long (s)
  double threshold_sigma = 5.0;  ///< a step between two blocks' means beyond this many sigma of the block noise is a transition
  /// ... and beyond this floor (deg/s): the threshold of a noise-free output (sigma 0).
  double min_step_dps = 0.05;
  std::size_t min_blocks = 3;    ///< a plateau keeps at least this many blocks after its two edge blocks are dropped
};

/// One plateau of the schedule, as found in the output.
struct OutputPlateau {
  double rate_dps = 0.0;    ///< the schedule's rate given to it (deg/s)
  double output_dps = 0.0;  ///< the mean output over its kept samples (deg/s)
  double start_s = 0.0;     ///< its first kept sample, from the log's first time stamp (s)
  double end_s = 0.0;       ///< its last kept sample (s)
  SampleRun samples;        ///< its kept samples (0-based)
};

/// An IMU log's axis cut into readings by a given schedule.
struct ImuLogCut {
  ImuLogFormat format = ImuLogFormat::euroc;
  GyroAxis axis = GyroAxis::x;
  std::string column;              ///< the axis's column, as in the file
  double sample_rate_hz = 0.0;     ///< of the time stamps (Eq. 6.11)
  std::size_t block_samples = 0;   ///< samples per block (round(block_s · fs), at least 2)
  double block_noise_dps = 0.0;    ///< sigma of the step between consecutive blocks (1.4826 · median |step|, deg/s)
  double threshold_dps = 0.0;      ///< a larger step is a transition (deg/s)
  std::vector<OutputPlateau> plateaus;  ///< one per given rate, in time order
  /// The readings: rate_ref_dps the given rate, output_v the axis's output in deg/s (the log's
  /// rad/s converted; the calibration's "V" is deg/s), time_s from the first time stamp, line the
  /// sample's number (1-based; the IMU reader keeps no line numbers).
  LogCut cut;
};

/// Find the plateaus of `axis`'s output (Eq. 5.19: block means, a transition where consecutive
/// means step by more than max(threshold_sigma · sigma, min_step_dps), each run of steady blocks
/// less its two edge blocks a plateau when min_blocks remain), give them `rates_dps` in order,
/// and cut readings from each (cut_runs, Eq. 5.15). The other axes are not kept.
/// @throws InputError ("rates") when fewer than two rates are given, two adjacent rates are equal
///         (no transition between them to find), or the count of plateaus found differs from the
///         count of rates (both named, with the outputs found; nothing is guessed); ("block_s")
///         for a block that is not positive or leaves fewer than 3 blocks; ("threshold_sigma",
///         "min_step_dps", "min_blocks") for a bad option; as cut_runs for a bad cut option; naming
///         the plateau too short for a reading.
ImuLogCut cut_imu_log(ImuLog log, GyroAxis axis, const std::vector<double>& rates_dps,
                      const OutputPlateauOptions& find, const PlateauCutOptions& cut);

}  // namespace gyrochain
