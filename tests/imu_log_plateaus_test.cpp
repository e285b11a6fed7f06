// Tests of the plateaus found in an IMU log's own output (Eq. 5.19) and the calibration they give:
// a generated EuRoC and Kalibr run of a rate table with known a and b, the count refusal, and
// the thresholds.
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "gyrochain/calibrate.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/imu_log.hpp"
#include "gyrochain/imu_log_plateaus.hpp"

using namespace gyrochain;

namespace {

// A rate-table run at fs: each rate held `hold_s`, linear ramps of `ramp_s` between, read by a
// gyro whose output is (omega - b)/a plus white noise of `sigma_dps` per sample, on the axis
// `axis` (the other two: noise only).
struct Run {
  std::vector<double> rates_dps;
  double a = 1.02, b = 0.3;  // omega = a * output + b (Eq. 4), deg/s
  double fs = 100.0, hold_s = 20.0, ramp_s = 2.0, sigma_dps = 0.05;
  int axis = 1;
  unsigned seed = 7;
};

std::string log_text(const Run& r, ImuLogFormat format) {
  std::vector<double> omega;
  for (std::size_t p = 0; p < r.rates_dps.size(); ++p) {
    if (p > 0) {
      const auto n = static_cast<int>(r.ramp_s * r.fs);
      for (int i = 0; i < n; ++i)
        omega.push_back(r.rates_dps[p - 1] + (r.rates_dps[p] - r.rates_dps[p - 1]) * (i + 0.5) / n);
    }
    omega.insert(omega.end(), static_cast<std::size_t>(r.hold_s * r.fs), r.rates_dps[p]);
  }
  std::mt19937_64 rng(r.seed);
  std::normal_distribution<double> noise(0.0, r.sigma_dps);
  std::vector<std::vector<double>> gyro(3, std::vector<double>(omega.size()));
  for (std::size_t i = 0; i < omega.size(); ++i)
    for (int k = 0; k < 3; ++k)
      gyro[k][i] = (k == r.axis ? (omega[i] - r.b) / r.a : 0.0) + noise(rng);
  return imu_log_csv(format, r.fs, gyro);
}

ImuLogCut cut_of(const Run& r, ImuLogFormat format, const std::vector<double>& rates, PlateauCutOptions cut = {}) {
  cut.interval_s = 5.0;
  return cut_imu_log(parse_imu_log(log_text(r, format), "run.csv"), static_cast<GyroAxis>(r.axis), rates, {}, cut);
}

const std::vector<double> schedule = {-150, -100, -50, 0, 50, 100, 150};

}  // namespace

TEST_CASE("a generated EuRoC and Kalibr rate-table run gives back its a and b within the fit's interval",
          "[imu_log_plateaus]") {
  // The 95 % intervals over 40 seeds (EuRoC and Kalibr alternately) hold a and b in 34 or more:
  // a binomial(40, 0.95) falls below 34 with probability 0.014.
  Run r;
  r.rates_dps = schedule;
  int slope_in = 0, intercept_in = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    {
      const ImuLogFormat format = seed % 2 ? ImuLogFormat::euroc : ImuLogFormat::kalibr;
      r.seed = seed;
      const ImuLogCut c = cut_of(r, format, schedule);
      REQUIRE(c.plateaus.size() == 7);
      CHECK(c.column == (format == ImuLogFormat::euroc ? "w_RS_S_y [rad s^-1]" : "omega_y"));
      // 20 s held, 1 s edge blocks dropped each side: 18 s, so 3 readings of 5 s per plateau.
      CHECK(c.cut.readings.list.size() == 21);
      for (std::size_t p = 0; p < 7; ++p) {
        CHECK(c.plateaus[p].rate_dps == schedule[p]);
        CHECK(c.plateaus[p].output_dps == Approx((schedule[p] - r.b) / r.a).margin(0.02));
      }
      CalibrationOptions o;
      o.null_v = 0.0;
      const Calibration cal = calibrate(c.cut.readings, o);
      REQUIRE(cal.fit.slope_ci95);
      REQUIRE(cal.fit.intercept_ci95);
      slope_in += (*cal.fit.slope_ci95)[0] <= r.a && r.a <= (*cal.fit.slope_ci95)[1];
      intercept_in += (*cal.fit.intercept_ci95)[0] <= r.b && r.b <= (*cal.fit.intercept_ci95)[1];
      // The interval is the noise's, not a wide one that holds anything: 0.05 deg/s per sample
      // over 500-sample readings gives a slope interval of about 1e-4.
      CHECK((*cal.fit.slope_ci95)[1] - (*cal.fit.slope_ci95)[0] < 1e-3);
    }
  }
  CHECK(slope_in >= 34);
  CHECK(intercept_in >= 34);
}

TEST_CASE("the count of plateaus found and of rates given must agree: nothing is guessed", "[imu_log_plateaus]") {
  Run r;
  r.rates_dps = schedule;
  const std::vector<double> six(schedule.begin(), schedule.end() - 1);
  REQUIRE_THROWS_WITH(cut_of(r, ImuLogFormat::euroc, six),
                      Catch::StartsWith("rates: 7 plateaus found in the output of axis y of run.csv (at ") &&
                          Catch::Contains("), 6 rates given: give one rate per plateau, in the order the table ran"));
  std::vector<double> eight = schedule;
  eight.push_back(200);
  REQUIRE_THROWS_WITH(cut_of(r, ImuLogFormat::euroc, eight), Catch::Contains("7 plateaus found") && Catch::Contains("8 rates given"));
  REQUIRE_THROWS_WITH(cut_of(r, ImuLogFormat::euroc, {0, 0, 50, 100, 150, 200, 250}),
                      Catch::StartsWith("rates: rates 1 and 2 are both 0 deg/s"));
  REQUIRE_THROWS_WITH(cut_of(r, ImuLogFormat::euroc, {100}), Catch::StartsWith("rates: 1 rate given"));
  // The axis that did not turn holds one plateau.
  REQUIRE_THROWS_WITH(cut_imu_log(parse_imu_log(log_text(r, ImuLogFormat::euroc), "run.csv"), GyroAxis::x, schedule, {}, {}),
                      Catch::StartsWith("rates: 1 plateaus found in the output of axis x"));
}

TEST_CASE("the transition threshold is 5 sigma of the block steps, floored, and edge blocks are dropped",
          "[imu_log_plateaus]") {
  Run r;
  r.rates_dps = schedule;
  r.sigma_dps = 0.5;  // 1 s blocks of 100 samples: sigma of a block mean 0.05, of a step 0.0707
  r.hold_s = 100.0;   // 700 steady blocks to 18 of the ramps, which raise the median a little
  const ImuLogCut c = cut_of(r, ImuLogFormat::euroc, schedule);
  CHECK(c.block_samples == 100);
  CHECK(c.block_noise_dps == Approx(0.5 * std::sqrt(2.0 / 100.0)).epsilon(0.1));
  CHECK(c.threshold_dps == Approx(5.0 * c.block_noise_dps));
  // The first plateau: samples 0..9999 held; blocks 0..99 steady (block 100 holds the ramp's
  // start), less its edge blocks: 1 to 98, samples 100 to 9899.
  CHECK(c.plateaus[0].samples.first == 100);
  CHECK(c.plateaus[0].samples.last == 9899);
  r.hold_s = 20.0;
  // A noise-free output: sigma 0, the floor (min_step_dps) is the threshold.
  r.sigma_dps = 0.0;
  const ImuLogCut quiet = cut_of(r, ImuLogFormat::euroc, schedule);
  CHECK(quiet.block_noise_dps == 0.0);
  CHECK(quiet.threshold_dps == 0.05);
  // A plateau too short for a reading is refused, not dropped with its rate.
  PlateauCutOptions long_settle;
  long_settle.settle_s = 15.0;
  REQUIRE_THROWS_WITH(cut_of(r, ImuLogFormat::euroc, schedule, long_settle),
                      Catch::StartsWith("interval_s: plateau 1 (-150 deg/s, 1 to 18.99 s) is too short for a reading"));
}
