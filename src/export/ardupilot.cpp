// The `ardupilot` export: ArduPilot EKF3's EK3_GYRO_P_NSE (rad/s) and EK3_GBIAS_P_NSE (rad/s^2)
// as a Mission Planner / MAVProxy parameter file (ArduPilot libraries/AP_NavEKF3/AP_NavEKF3.cpp;
// docs/noise-formats.md, "ardupilot"): per-step figures at EKF3's 12 ms target step.
#include <fmt/format.h>

#include "formats.hpp"
#include "noise_figures.hpp"

namespace gyrochain::detail {

namespace {

const EkfFormat ardupilot_keys = {"ardupilot", "ArduPilot EKF3 (parameter file)", "EK3_GYRO_P_NSE", "EK3_GBIAS_P_NSE", 0.012,
                                  "EKF3's target step EKF_TARGET_DT"};

std::string ardupilot(const ExportRequest& r) {
  EkfStep e = ekf_step(r, ardupilot_keys);
  e.header.push_back("EKF3 steps a whole number of main-loop frames, the first count reaching EKF_TARGET_DT less half a");
  e.header.push_back("  frame (AP_NavEKF3_Measurements.cpp, readIMUData): 12.5 ms at a 400 Hz loop (" + r.param_words +
                     " ekf_step_s=0.0125),");
  e.header.push_back("  13.3 ms at 300 Hz, 12 ms at 1 kHz.");
  e.header.push_back("EKF2 takes the same figures as EK2_GYRO_P_NSE and EK2_GBIAS_P_NSE.");
  std::string s = commented(e.header, "#");
  for (const auto& [key, value] : ekf_rows(e, ardupilot_keys)) s += fmt::format("{},{}\n", key, num(value));
  return s;
}

}  // namespace

ExportFormat ardupilot_format() {
  return {"ardupilot", "ArduPilot EKF3 parameter file: EK3_GYRO_P_NSE, EK3_GBIAS_P_NSE per 12 ms step", ".parm",
          {{"ekf_step_s", "the EKF's prediction step (s); default 0.012"}}, ardupilot};
}

}  // namespace gyrochain::detail
