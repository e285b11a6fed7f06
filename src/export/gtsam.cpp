// The `gtsam` export: a Python script setting GTSAM's PreintegrationCombinedParams covariances
// (gtsam/navigation/PreintegrationParams.h, CombinedImuFactor.h; docs/noise-formats.md,
// "gtsam"): continuous-time variances, sigma^2 of the densities in rad.
#include <fmt/format.h>

#include "formats.hpp"
#include "noise_figures.hpp"

namespace gyrochain::detail {

namespace {

std::string gtsam(const ExportRequest& r) {
  const NoiseFigures f = noise_figures(r);
  const double k = required_figure(r, f.rrw_rad, "gtsam", "biasOmegaCovariance", "the rate random walk K", f.why_no_rrw,
                                   "gyroscope_random_walk", Unit::none);
  const double acc_n = user_figure(r, "gtsam", "accelerometer_noise_density", "accelerometer_noise_density (m/s^2/sqrt(Hz))");
  const double acc_w = user_figure(r, "gtsam", "accelerometer_random_walk", "accelerometer_random_walk (m/s^3/sqrt(Hz))");
  std::vector<std::string> h = noise_header(r, f, "gtsam", "GTSAM (PreintegrationCombinedParams)");
  h.push_back("Convention: continuous-time covariances, the squares of the densities: gyroscopeCovariance = N^2 I");
  h.push_back("  ((rad/s)^2/Hz), N the Allan deviation at tau = 1 s (the two-sided level; a one-sided datasheet density n");
  h.push_back("  is sqrt(2) N); biasOmegaCovariance = K^2 I ((rad/s^2)^2/Hz). The accelerometer figures are the user's");
  h.push_back("  (--param); integrationCovariance and gravity are GTSAM's defaults (MakeSharedU: 9.81 m/s^2, up).");
  std::string s = commented(h, "#");
  s += "import numpy as np\nimport gtsam\n\n";
  s += "params = gtsam.PreintegrationCombinedParams.MakeSharedU()\n";
  s += fmt::format("params.setGyroscopeCovariance({} * np.eye(3))\n", num(f.arw_rad * f.arw_rad));
  s += fmt::format("params.setBiasOmegaCovariance({} * np.eye(3))\n", num(k * k));
  s += fmt::format("params.setAccelerometerCovariance({} * np.eye(3))\n", num(acc_n * acc_n));
  s += fmt::format("params.setBiasAccCovariance({} * np.eye(3))\n", num(acc_w * acc_w));
  return s;
}

}  // namespace

ExportFormat gtsam_format() {
  return {"gtsam", "GTSAM PreintegrationCombinedParams (Python): gyroscopeCovariance, biasOmegaCovariance (rad^2)", ".py",
          {{"accelerometer_noise_density", "the accelerometer's white noise (m/s^2/sqrt(Hz)); required"},
           {"accelerometer_random_walk", "the accelerometer's bias random walk (m/s^3/sqrt(Hz)); required"},
           {"gyroscope_random_walk", "K (rad/s^2/sqrt(Hz)) when the figures have none (the datasheet route)"}},
          gtsam};
}

}  // namespace gyrochain::detail
