// The plateaus of an IMU log's own output (imu_log_plateaus.hpp, docs/theory.md Eq. 5.19).
#include "gyrochain/imu_log_plateaus.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/core.h>

#include "gyrochain/error.hpp"

namespace gyrochain {

namespace {

void check_find_options(const OutputPlateauOptions& o) {
  if (!(o.block_s > 0.0) || !std::isfinite(o.block_s))
    throw InputError("block_s", fmt::format("must be > 0 s, got {:g}", o.block_s));
  if (!(o.threshold_sigma > 0.0) || !std::isfinite(o.threshold_sigma))
    throw InputError("threshold_sigma", fmt::format("must be > 0, got {:g}", o.threshold_sigma));
  if (!(o.min_step_dps > 0.0) || !std::isfinite(o.min_step_dps))
    throw InputError("min_step_dps", fmt::format("must be > 0 deg/s, got {:g}", o.min_step_dps));
  if (o.min_blocks < 1) throw InputError("min_blocks", "must be at least 1");
}

void check_rates(const std::vector<double>& rates) {
  if (rates.size() < 2)
    throw InputError("rates", fmt::format("{} rate given; a calibration needs the schedule's rates, at least two", rates.size()));
  for (std::size_t i = 0; i < rates.size(); ++i) {
    if (!std::isfinite(rates[i])) throw InputError("rates", fmt::format("rate {} is not finite", i + 1));
    if (i > 0 && rates[i] == rates[i - 1])
      throw InputError("rates", fmt::format("rates {} and {} are both {:g} deg/s: two adjacent plateaus at one rate have "
                                            "no transition between them to find; give the rate once",
                                            i, i + 1, rates[i]));
  }
}

// The found plateaus' mean outputs, for the mismatch message (the first 24).
std::string outputs_text(const std::vector<OutputPlateau>& found) {
  std::string s;
  for (std::size_t i = 0; i < found.size() && i < 24; ++i) s += (i ? ", " : "") + fmt::format("{:.4g}", found[i].output_dps);
  if (found.size() > 24) s += ", ...";
  return s;
}

}  // namespace

ImuLogCut cut_imu_log(ImuLog log, GyroAxis axis, const std::vector<double>& rates, const OutputPlateauOptions& find,
                      const PlateauCutOptions& cut_options) {
  check_find_options(find);
  check_rates(rates);
  ImuLogCut out;
  out.format = log.format;
  out.axis = axis;
  out.sample_rate_hz = log.sample_rate_hz;
  const auto it = std::find_if(log.gyro.begin(), log.gyro.end(), [&](const ImuAxis& a) { return a.axis == axis; });
  if (it == log.gyro.end()) throw InputError("axis", "the log " + log.path + " has no gyro axis " + to_string(axis));
  out.column = it->column;
  std::vector<double> y = std::move(it->rate_dps);
  std::vector<ImuAxis>().swap(log.gyro);  // the other axes are not needed
  const std::size_t n = y.size();

  // Eq. 5.19: block means m_k, steps d_k = m_k - m_(k-1), their robust sigma, the threshold.
  const auto b = static_cast<std::size_t>(std::max(2.0, std::round(find.block_s * log.sample_rate_hz)));
  const std::size_t blocks = n / b;
  if (blocks < 3)
    throw InputError("block_s", fmt::format("blocks of {:g} s ({} samples) leave {} of the log's {} samples; give a "
                                            "shorter block", find.block_s, b, blocks, n));
  out.block_samples = b;
  std::vector<double> mean(blocks);
  for (std::size_t k = 0; k < blocks; ++k) {
    double s = 0.0;
    for (std::size_t i = k * b; i < (k + 1) * b; ++i) s += y[i];
    mean[k] = s / static_cast<double>(b);
  }
  std::vector<double> steps(blocks - 1);
  for (std::size_t k = 1; k < blocks; ++k) steps[k - 1] = std::abs(mean[k] - mean[k - 1]);
  std::vector<double> sorted = steps;
  const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), mid, sorted.end());
  out.block_noise_dps = 1.4826 * *mid;  // the median of |d| is the plateaus' noise: transitions are few blocks
  out.threshold_dps = std::max(find.threshold_sigma * out.block_noise_dps, find.min_step_dps);

  // Runs of steady blocks; each less its two edge blocks (which may hold part of a transition)
  // is a plateau when min_blocks remain.
  std::vector<OutputPlateau> found;
  std::size_t start = 0;
  for (std::size_t k = 1; k <= blocks; ++k) {
    if (k < blocks && steps[k - 1] <= out.threshold_dps) continue;
    const std::size_t last = k - 1;
    if (last - start + 1 >= find.min_blocks + 2) {
      OutputPlateau p;
      p.samples = {(start + 1) * b, last * b - 1};
      double s = 0.0;
      for (std::size_t i = p.samples.first; i <= p.samples.last; ++i) s += y[i];
      p.output_dps = s / static_cast<double>(p.samples.last - p.samples.first + 1);
      found.push_back(p);
    }
    start = k;
  }
  if (found.size() != rates.size())
    throw InputError("rates", fmt::format("{} plateaus found in the output of axis {} of {} (at {} deg/s), {} rates "
                                          "given: give one rate per plateau, in the order the table ran (a plateau is "
                                          "a run of at least {} blocks of {:g} s whose means step by at most {:.3g} deg/s)",
                                          found.size(), to_string(axis), log.path, outputs_text(found), rates.size(),
                                          find.min_blocks + 2, find.block_s, out.threshold_dps));

  // The readings, cut from the plateaus as a rate-table log's (Eq. 5.15); the samples between
  // them have no rate.
  RateLog rl;
  rl.origin = log.path;
  rl.time_s.resize(n);
  for (std::size_t i = 0; i < n; ++i) rl.time_s[i] = static_cast<double>(log.time_ns[i] - log.time_ns[0]) * 1e-9;
  std::vector<std::int64_t>().swap(log.time_ns);
  rl.rate_dps.assign(n, std::numeric_limits<double>::quiet_NaN());
  std::vector<SampleRun> runs;
  for (std::size_t p = 0; p < found.size(); ++p) {
    found[p].rate_dps = rates[p];
    found[p].start_s = rl.time_s[found[p].samples.first];
    found[p].end_s = rl.time_s[found[p].samples.last];
    std::fill(rl.rate_dps.begin() + static_cast<std::ptrdiff_t>(found[p].samples.first),
              rl.rate_dps.begin() + static_cast<std::ptrdiff_t>(found[p].samples.last) + 1, rates[p]);
    runs.push_back(found[p].samples);
  }
  rl.output_v = std::move(y);
  rl.line.resize(n);
  for (std::size_t i = 0; i < n; ++i) rl.line[i] = i + 1;
  out.cut = cut_runs(rl, runs, cut_options);
  // Every plateau must give a reading: one left out would leave its rate with no data.
  for (std::size_t p = 0, q = 0; p < found.size(); ++p, ++q)
    if (q >= out.cut.plateaus.size() || out.cut.plateaus[q].start_s != found[p].start_s)
      throw InputError("interval_s", fmt::format("plateau {} ({:g} deg/s, {:.6g} to {:.6g} s) is too short for a reading "
                                                 "of {:g} s after a settling of {:g} s; give a shorter interval or settling",
                                                 p + 1, rates[p], found[p].start_s, found[p].end_s,
                                                 cut_options.window_s > 0.0 ? cut_options.window_s : cut_options.interval_s,
                                                 cut_options.settle_s));
  out.plateaus = std::move(found);
  return out;
}

}  // namespace gyrochain
