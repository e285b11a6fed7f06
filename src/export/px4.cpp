// The `px4` export: PX4 EKF2's gyro noise parameters EKF2_GYR_NOISE (rad/s) and EKF2_GYR_B_NOISE
// (rad/s^2) in QGroundControl's parameter file (PX4-Autopilot src/modules/ekf2/module.yaml;
// docs/noise-formats.md, "px4"): per-step figures at the EKF's 10 ms step.
#include <fmt/format.h>

#include "formats.hpp"
#include "noise_figures.hpp"

namespace gyrochain::detail {

namespace {

std::string px4(const ExportRequest& r) {
  const NoiseFigures f = noise_figures(r);
  const double dt = ekf_step_s(r, "ekf_step_s", 0.01);
  std::vector<std::string> h = noise_header(r, f, "px4", "PX4 EKF2 (QGroundControl parameter file)");
  h.push_back(fmt::format("Convention: per-step sigmas at the EKF's prediction step dt = {} s ({}):", num(dt),
                          r.params.count("ekf_step_s") ? "given by --param ekf_step_s" : "EKF2's 10 ms filter update period"));
  h.push_back("  EKF2_GYR_NOISE = N / sqrt(dt) (rad/s), N the Allan deviation at tau = 1 s (the two-sided level;");
  h.push_back("  a one-sided datasheet density n is sqrt(2) N); EKF2_GYR_B_NOISE = K / sqrt(dt) (rad/s^2).");
  if (!f.rrw_rad) h.push_back("EKF2_GYR_B_NOISE is not written: K is not known (" + f.why_no_rrw + "); the vehicle keeps its value.");
  h.push_back("Load it in QGroundControl (Parameters, Tools, Load from file).");
  std::string s = commented(h, "#");
  s += "#\n# Vehicle-Id Component-Id Name Value Type\n";
  s += fmt::format("1\t1\tEKF2_GYR_NOISE\t{}\t9\n", num(per_step_sigma(f.arw_rad, dt)));
  if (f.rrw_rad) s += fmt::format("1\t1\tEKF2_GYR_B_NOISE\t{}\t9\n", num(per_step_sigma(*f.rrw_rad, dt)));
  return s;
}

}  // namespace

ExportFormat px4_format() {
  return {"px4", "PX4 EKF2 parameter file (QGroundControl): EKF2_GYR_NOISE, EKF2_GYR_B_NOISE per 10 ms step", ".params",
          {{"ekf_step_s", "the EKF's prediction step (s); default 0.01"}}, px4};
}

}  // namespace gyrochain::detail
