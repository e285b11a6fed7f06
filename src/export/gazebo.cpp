// The `gazebo` export: an SDFormat IMU sensor whose angular_velocity noise elements carry the
// gyro's figures (sdformat's noise.sdf: stddev, dynamic_bias_stddev,
// dynamic_bias_correlation_time; docs/noise-formats.md, "gazebo"): per-sample sigma at the
// sensor's update rate and the Gauss-Markov bias with its correlation time.
#include <cctype>

#include <fmt/format.h>

#include "formats.hpp"
#include "noise_figures.hpp"

namespace gyrochain::detail {

namespace {

// Text safe inside an XML comment, where "--" may not stand (XML 1.0 section 2.5): an option
// "--NAME" is written "option NAME" ("export option format gazebo"); any other "--" (in a file
// name) is split.
std::string xml_comment_text(std::string s) {
  for (std::size_t i = 0; (i = s.find("--", i)) != std::string::npos;) {
    const bool option = i + 2 < s.size() && std::isalpha(static_cast<unsigned char>(s[i + 2])) &&
                        (i == 0 || s[i - 1] == ' ' || s[i - 1] == '(');
    s.replace(i, 2, option ? "option " : "- -");
  }
  return s;
}

std::string gazebo(const ExportRequest& r) {
  const NoiseFigures f = noise_figures(r);
  const double rate = figures_rate_hz(r, f, "gazebo", "update_rate_hz");
  std::vector<std::string> h = noise_header(r, f, "gazebo", "Gazebo (SDFormat IMU sensor)");
  h.push_back(fmt::format("Convention: stddev is the per-sample sigma N sqrt(update_rate) (rad/s) at {} Hz ({}),", num(rate),
                          r.params.count("update_rate_hz") ? "given by " + r.param_words + " update_rate_hz" : f.rate_source));
  h.push_back("  N the Allan deviation at tau = 1 s (the two-sided level; a one-sided datasheet density n is sqrt(2) N);");
  if (f.tc_s) {
    h.push_back("  dynamic_bias_stddev = sigma_b (rad/s) and dynamic_bias_correlation_time = T_c (s): the first-order Gauss-Markov bias.");
    h.push_back(tc_line(f));
  } else {
    h.push_back("  no dynamic bias: the Gauss-Markov bias is not known (" + f.why_no_tc + ").");
  }
  // SDFormat has an element per axis; the figures are one set (a multi-axis Allan file's worst
  // axis: noise_figures), written on each, and the comment says so.
  h.push_back(f.axes > 1 ? fmt::format("The same figures on x, y and z: the worst over the log's {} axes (as above), not each axis's own.", f.axes)
                         : std::string("The same figures on x, y and z (one gyro's)."));
  h.push_back("No accelerometer figures: a gyro chain has none; add linear_acceleration yourself.");
  std::string s = "<?xml version=\"1.0\"?>\n<!--\n";
  for (const std::string& l : h) s += "  " + xml_comment_text(l) + "\n";
  s += "-->\n<sensor name=\"imu_sensor\" type=\"imu\">\n";
  s += fmt::format("  <update_rate>{}</update_rate>\n  <imu>\n    <angular_velocity>\n", num(rate));
  for (const char* axis : {"x", "y", "z"}) {
    s += fmt::format("      <{}>\n        <noise type=\"gaussian\">\n          <mean>0</mean>\n", axis);
    s += fmt::format("          <stddev>{}</stddev>\n", num(f.arw_rad * std::sqrt(rate)));
    if (f.tc_s) {
      s += fmt::format("          <dynamic_bias_stddev>{}</dynamic_bias_stddev>\n", num(*f.gm_sigma_rad));
      s += fmt::format("          <dynamic_bias_correlation_time>{}</dynamic_bias_correlation_time>\n", num(*f.tc_s));
    }
    s += fmt::format("        </noise>\n      </{}>\n", axis);
  }
  s += "    </angular_velocity>\n  </imu>\n</sensor>\n";
  return s;
}

}  // namespace

ExportFormat gazebo_format() {
  return {"gazebo", "Gazebo SDFormat IMU sensor: gyro noise stddev per sample, Gauss-Markov bias and its correlation time",
          ".sdf", {{"update_rate_hz", "the sensor's rate (Hz) when the figures have none; overrides"}}, gazebo};
}

}  // namespace gyrochain::detail
