// The CLI's flag for each request field the presentation layer raises at (src/present/ names the
// fields, never a flag): one table per request, passed to present::with_flag_names around the
// call and to the present functions whose message names another field. Shared with the Python
// module, which gives the CLI's messages.
#pragma once

#include "present/requests.hpp"

namespace gyrochain::cli_flags {

using present::FlagName;

/// simulate's profile (present::ProfileArgs).
inline constexpr FlagName profile[] = {{"profile", "--profile"},   {"constant_dps", "--constant"},
                                       {"step_dps", "--step"},     {"ramp_dps_per_s", "--ramp"},
                                       {"sine", "--sine"},         {"duration_s", "--duration"}};
/// simulate's run options (present::simulation_options_arg).
inline constexpr FlagName simulation[] = {{"method", "--method"},
                                          {"sample_rate_hz", "--fs"},
                                          {"seed", "--seed"},
                                          {"self_test_column", "--self-test-column"},
                                          {"off", "--off"}};
/// The simulation itself (simulate()): its refusal of the sample rate.
inline constexpr FlagName simulation_run[] = {{"sample_rate_hz", "--fs"}};
/// response's sweep (present::ResponseArgs).
inline constexpr FlagName response[] = {{"from_hz", "--from"}, {"to_hz", "--to"}, {"points", "--points"}};
/// A design's changes (present::design_arg): "--set cout=27n: ...", the item after the flag.
inline constexpr FlagName design_sets[] = {{"set", "--set", true}};
/// export's options (present::ExportArgs, present::export_sets); a --set or --allan item follows
/// its flag. A format's figure is given by --set as the design's changes are (--param is its
/// older spelling), so a "param" is named --set.
inline constexpr FlagName export_args[] = {{"format", "--format"},
                                           {"inflate", "--inflate"},
                                           {"date", "--date"},
                                           {"set", "--set", true},
                                           {"param", "--set", true},
                                           {"allan_file", "--allan", true}};
/// calibrate --log --rates on an IMU log (present::ImuCalibrationArgs, cut_imu_log).
inline constexpr FlagName imu_calibration[] = {{"rates", "--rates"},           {"axis", "--axis"},
                                               {"block_s", "--block"},         {"min_step_dps", "--rate-tolerance"},
                                               {"rate_tolerance_dps", "--rate-tolerance"},
                                               {"settle_s", "--settle"},       {"interval_s", "--interval"},
                                               {"window_s", "--window"}};
/// How export's fixes name the Allan file and a figure given by hand (present::ExportArgs).
inline constexpr const char* export_allan_words = "--allan FILE";
inline constexpr const char* export_param_words = "--set";

}  // namespace gyrochain::cli_flags
