// `calibrate --log --rates R --axis A` on an EuRoC or Kalibr log, and the Python module's
// calibrate(log, rates=, axis=): the arguments as the user types them, the one run (the plateaus
// found in the axis's own output, given the rates, cut and fitted) and its JSON, so that both
// front ends give the same numbers and the same messages.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "gyrochain/calibrate.hpp"
#include "gyrochain/imu_log_plateaus.hpp"
#include "gyrochain/rate_log.hpp"

namespace gyrochain::present {

/// The request as typed (engineering suffixes allowed); empty rates: not this path.
struct ImuCalibrationArgs {
  std::string rates;   ///< the table's schedule, "R1,R2,..." in deg/s, in the order it ran
  std::string axis;    ///< "x", "y" or "z"
  std::string block = "1";        ///< block_s (s), Eq. 5.19
  std::string settle = "0";       ///< settle_s (s), dropped after each plateau's edge block
  std::string interval = "30";    ///< interval_s (s), Eq. 5.15
  std::string window = "0";       ///< window_s (s); 0: the interval
  std::string tolerance = "0.05"; ///< min_step_dps (deg/s): the floor of the transition threshold
};

/// What the run found and fitted.
struct ImuCalibrationRun {
  ImuLogCut log;
  OutputPlateauOptions find;
  PlateauCutOptions cut;
  Calibration calibration;  ///< from 0 deg/s of output (the null of an IMU's rate): null_v = 0
};

/// Read the IMU log `path` (read_imu_log), find and cut the axis's plateaus (cut_imu_log) and fit
/// them (calibrate, null 0).
/// @throws InputError at the fields rates, axis, block_s, min_step_dps, settle_s, interval_s,
///         window_s (a front end names them by its flags, cli_flags::imu_calibration), naming the
///         file when it is not an EuRoC or Kalibr log; as read_imu_log, cut_imu_log, calibrate.
ImuCalibrationRun run_imu_calibration(const std::string& path, const ImuCalibrationArgs& args);

/// The refusal of a front end's option that an IMU log's calibration does not take (`flag`: the
/// CLI's --design, --null, --codes, the temperature and column options; the module's keywords by
/// those flags' names): the output is the IMU's own rate, from 0 deg/s.
InputError not_with_rates(const std::string& flag);

/// The "log" object of calibrate --log --json: the cut's options, plateaus and warnings.
nlohmann::json log_cut_json(const LogCut& cut, const PlateauCutOptions& options);

/// calibrate --log --rates --json: the calibration file's object, "log" (log_cut_json) and
/// "imu_log" (the format, axis, unit conversion, the schedule and the plateau search's figures).
nlohmann::json imu_calibration_json(const ImuCalibrationRun& run);

}  // namespace gyrochain::present
