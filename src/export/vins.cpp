// The `vins` export: the IMU block of a VINS-Mono / VINS-Fusion config (HKUST-Aerial-Robotics
// VINS-Fusion config/euroc/euroc_mono_imu_config.yaml; docs/noise-formats.md, "vins"): acc_n,
// gyr_n, acc_w, gyr_w, continuous-time densities in rad, in OpenCV's YAML.
#include <fmt/format.h>

#include "formats.hpp"
#include "noise_figures.hpp"

namespace gyrochain::detail {

namespace {

std::string vins(const ExportRequest& r) {
  const NoiseFigures f = noise_figures(r);
  const double k = rrw_figure(r, f, "vins", "gyr_w", "gyr_w");
  const AccelFigures acc = accel_figures(r, "vins", "acc_n", "acc_w");
  std::vector<std::string> h = noise_header(r, f, "vins", "VINS-Mono / VINS-Fusion (the IMU block of the config)");
  h.push_back("Convention: continuous-time densities (the config's comments say \"standard deviation\"; the");
  h.push_back("  estimator scales them by the IMU's step), the two-sided level: gyr_n = N, the Allan deviation");
  h.push_back("  at tau = 1 s (a one-sided datasheet density n is sqrt(2) N). Units rad, s, Hz.");
  h.push_back("Merge these keys into your estimator's config (cameras, extrinsics, g_norm are yours).");
  std::string y = "%YAML:1.0\n";
  y += commented(h, "#");
  y += "imu: 1\nimu_topic: \"/imu0\"  # set yours\n";
  y += fmt::format("acc_n: {}  # m/s^2/sqrt(Hz), the user's ({})\n", num(acc.noise_density), r.param_words);
  y += fmt::format("gyr_n: {}  # rad/s/sqrt(Hz): N\n", num(f.arw_rad));
  y += fmt::format("acc_w: {}  # m/s^3/sqrt(Hz), the user's ({})\n", num(acc.random_walk), r.param_words);
  y += fmt::format("gyr_w: {}  # rad/s^2/sqrt(Hz): K{}\n", num(k), f.rrw_rad ? "" : ", the user's (" + r.param_words + ")");
  return y;
}

}  // namespace

ExportFormat vins_format() {
  return {"vins", "VINS-Mono/VINS-Fusion config IMU block: acc_n, gyr_n, acc_w, gyr_w (rad)", ".yaml",
          accel_and_rrw_parameters("acc_n", "acc_w", "gyr_w"), vins};
}

}  // namespace gyrochain::detail
