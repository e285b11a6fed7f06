// The `openvins` export: OpenVINS's kalibr_imu_chain.yaml (rpng/open_vins config/*/
// kalibr_imu_chain.yaml; docs/noise-formats.md, "openvins"): Kalibr's keys under imu0, read by
// OpenCV's FileStorage, hence the %YAML:1.0 first line.
#include <fmt/format.h>

#include "formats.hpp"
#include "noise_figures.hpp"

namespace gyrochain::detail {

namespace {

std::string openvins(const ExportRequest& r) {
  const NoiseFigures f = noise_figures(r);
  const std::string body = kalibr_imu_yaml_body(r, f, "openvins", "  ");
  std::vector<std::string> h = noise_header(r, f, "openvins", "OpenVINS (kalibr_imu_chain.yaml)");
  for (const std::string& l : kalibr_convention()) h.push_back(l);
  h.push_back("T_i_b is the identity and the IMU intrinsics are left out (model kalibr): set yours.");
  std::string y = "%YAML:1.0 # OpenCV FileStorage reads this file; the first line must stay\n";
  y += commented(h, "#");
  y += "imu0:\n  T_i_b:\n    - [1.0, 0.0, 0.0, 0.0]\n    - [0.0, 1.0, 0.0, 0.0]\n    - [0.0, 0.0, 1.0, 0.0]\n"
       "    - [0.0, 0.0, 0.0, 1.0]\n";
  y += body;
  y += "  time_offset: 0.0\n  model: \"kalibr\"\n";
  return y;
}

}  // namespace

ExportFormat openvins_format() {
  return {"openvins", "OpenVINS kalibr_imu_chain.yaml: Kalibr's noise keys under imu0 (rad)", ".yaml",
          kalibr_parameters(), openvins};
}

}  // namespace gyrochain::detail
