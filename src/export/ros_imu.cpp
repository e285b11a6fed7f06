// The `ros-imu` export: sensor_msgs/Imu's angular_velocity_covariance (row-major 3x3, (rad/s)^2;
// ros/common_msgs sensor_msgs/msg/Imu.msg; docs/noise-formats.md, "ros-imu") as YAML: the
// per-sample variance of the rate through the chain's own noise bandwidth.
#include <fmt/format.h>

#include "formats.hpp"
#include "gyrochain/error.hpp"
#include "noise_figures.hpp"

namespace gyrochain::detail {

namespace {

std::string ros_imu(const ExportRequest& r) {
  const NoiseFigures f = noise_figures(r);
  if (!f.enbw_hz)
    throw InputError("format", "ros-imu: the variance needs the chain's noise bandwidth, which the design's response does "
                               "not give (no finite noise bandwidth)");
  // sigma^2 = n^2 ENBW with the one-sided density n = sqrt(2) N (Eq. 2.8, 6.9), plus the ADC's
  // q^2/12 on the datasheet route (a measured N already holds it).
  const double white = 2.0 * f.arw_rad * f.arw_rad * *f.enbw_hz;
  const double quant = (!f.measured && f.lsb_rad) ? *f.lsb_rad * *f.lsb_rad / 12.0 * f.inflate * f.inflate : 0.0;
  const double v = white + quant;
  std::vector<std::string> h = noise_header(r, f, "ros-imu", "ROS sensor_msgs/Imu (angular_velocity_covariance)");
  h.push_back(fmt::format("Convention: the per-sample variance (rad/s)^2 of one reading: 2 N^2 ENBW = {} with the chain's", num(white)));
  h.push_back(fmt::format("  noise bandwidth ENBW = {} Hz (from the design; 2 N^2 is the one-sided density squared),", num(*f.enbw_hz)));
  if (quant > 0.0)
    h.push_back(fmt::format("  plus the ADC's quantization q^2/12 = {} (q = {} rad/s, one code at the input).", num(quant), num(*f.lsb_rad)));
  else
    h.push_back(f.measured ? "  no quantization term added: the measured N holds it." : "  no quantization term: the design has no ADC.");
  h.push_back("The same variance on x, y and z, no correlation; row-major 3x3 as the message field.");
  std::string s = commented(h, "#");
  s += fmt::format("angular_velocity_covariance: [{0}, 0.0, 0.0, 0.0, {0}, 0.0, 0.0, 0.0, {0}]\n", num(v));
  return s;
}

}  // namespace

ExportFormat ros_imu_format() {
  return {"ros-imu", "ROS sensor_msgs/Imu angular_velocity_covariance (YAML): per-sample variance through the chain's ENBW",
          ".yaml", {}, ros_imu};
}

}  // namespace gyrochain::detail
