// The `ardupilot` export: ArduPilot EKF3's EK3_GYRO_P_NSE (rad/s) and EK3_GBIAS_P_NSE (rad/s^2)
// as a Mission Planner / MAVProxy parameter file (ArduPilot libraries/AP_NavEKF3/AP_NavEKF3.cpp;
// docs/noise-formats.md, "ardupilot"): per-step figures at EKF3's 12 ms target step.
#include <fmt/format.h>

#include "formats.hpp"
#include "noise_figures.hpp"

namespace gyrochain::detail {

namespace {

std::string ardupilot(const ExportRequest& r) {
  const NoiseFigures f = noise_figures(r);
  const double dt = ekf_step_s(r, "ekf_step_s", 0.012);
  std::vector<std::string> h = noise_header(r, f, "ardupilot", "ArduPilot EKF3 (parameter file)");
  h.push_back(fmt::format("Convention: per-step sigmas at the EKF's prediction step dt = {} s ({}):", num(dt),
                          r.params.count("ekf_step_s") ? "given by --param ekf_step_s" : "EKF3's target step EKF_TARGET_DT"));
  h.push_back("  EK3_GYRO_P_NSE = N / sqrt(dt) (rad/s), N the Allan deviation at tau = 1 s (the two-sided level;");
  h.push_back("  a one-sided datasheet density n is sqrt(2) N); EK3_GBIAS_P_NSE = K / sqrt(dt) (rad/s^2).");
  if (!f.rrw_rad) h.push_back("EK3_GBIAS_P_NSE is not written: K is not known (" + f.why_no_rrw + "); the vehicle keeps its value.");
  h.push_back("EKF2 takes the same figures as EK2_GYRO_P_NSE and EK2_GBIAS_P_NSE.");
  std::string s = commented(h, "#");
  s += fmt::format("EK3_GYRO_P_NSE,{}\n", num(per_step_sigma(f.arw_rad, dt)));
  if (f.rrw_rad) s += fmt::format("EK3_GBIAS_P_NSE,{}\n", num(per_step_sigma(*f.rrw_rad, dt)));
  return s;
}

}  // namespace

ExportFormat ardupilot_format() {
  return {"ardupilot", "ArduPilot EKF3 parameter file: EK3_GYRO_P_NSE, EK3_GBIAS_P_NSE per 12 ms step", ".parm",
          {{"ekf_step_s", "the EKF's prediction step (s); default 0.012"}}, ardupilot};
}

}  // namespace gyrochain::detail
