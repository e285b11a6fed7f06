// The `kalibr` export: Kalibr's IMU noise file imu.yaml (ethz-asl/kalibr wiki, "IMU Noise Model";
// docs/noise-formats.md, "kalibr"), continuous-time densities in rad.
#include <fmt/format.h>

#include "formats.hpp"
#include "noise_figures.hpp"

namespace gyrochain::detail {

std::string kalibr_imu_yaml_body(const ExportRequest& r, const NoiseFigures& f, const std::string& format,
                                 const std::string& indent) {
  const double k = rrw_figure(r, f, format, "gyroscope_random_walk", "gyroscope_random_walk");
  const AccelFigures acc = accel_figures(r, format, "accelerometer_noise_density", "accelerometer_random_walk");
  const double rate = figures_rate_hz(r, f, format, "update_rate_hz");
  std::string y;
  y += fmt::format("{}#Accelerometers (the user's, {}: a gyro chain has none)\n", indent, r.param_words);
  y += fmt::format("{}accelerometer_noise_density: {}  # m/s^2/sqrt(Hz)\n", indent, num(acc.noise_density));
  y += fmt::format("{}accelerometer_random_walk: {}  # m/s^3/sqrt(Hz)\n", indent, num(acc.random_walk));
  y += fmt::format("{}#Gyroscopes\n", indent);
  y += fmt::format("{}gyroscope_noise_density: {}  # rad/s/sqrt(Hz): N, Allan sigma at tau = 1 s\n", indent, num(f.arw_rad));
  y += fmt::format("{}gyroscope_random_walk: {}  # rad/s^2/sqrt(Hz): K{}\n", indent, num(k),
                   f.rrw_rad ? "" : ", the user's (" + r.param_words + ")");
  y += fmt::format("{}rostopic: /imu0  # the IMU's ROS topic: set yours\n", indent);
  y += fmt::format("{}update_rate: {}  # Hz ({}), for the discretization of the densities\n", indent, num(rate),
                   r.params.count("update_rate_hz") ? "given by " + r.param_words : f.rate_source);
  return y;
}

std::vector<std::string> kalibr_convention() {
  return {"Convention: continuous-time white-noise densities, the two-sided level: gyroscope_noise_density = N,",
          "  the Allan deviation at tau = 1 s (a one-sided datasheet density n is sqrt(2) N); the tool's",
          "  per-sample sigma is N sqrt(update_rate). Units rad, s, Hz."};
}

std::vector<ExportParameter> kalibr_parameters() {
  std::vector<ExportParameter> p =
      accel_and_rrw_parameters("accelerometer_noise_density", "accelerometer_random_walk", "gyroscope_random_walk");
  p.push_back({"update_rate_hz", "the IMU's rate (Hz) when the figures have none (a design without an ADC); overrides"});
  return p;
}

namespace {

std::string kalibr(const ExportRequest& r) {
  const NoiseFigures f = noise_figures(r);
  const std::string body = kalibr_imu_yaml_body(r, f, "kalibr", "");
  std::vector<std::string> h = noise_header(r, f, "kalibr", "Kalibr (imu.yaml)");
  for (const std::string& l : kalibr_convention()) h.push_back(l);
  return commented(h, "#") + body;
}

}  // namespace

ExportFormat kalibr_format() {
  return {"kalibr", "Kalibr imu.yaml: gyroscope_noise_density, gyroscope_random_walk (rad), update_rate", ".yaml",
          kalibr_parameters(), kalibr};
}

}  // namespace gyrochain::detail
