// Continuous rate-table logs: reading them, finding their plateaus, and cutting readings (Eq. 5.15).
#include "gyrochain/rate_log.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "csv.hpp"
#include "gyrochain/closed_form.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/step.hpp"
#include "gyrochain/units.hpp"

namespace gyrochain {

namespace {

std::vector<CsvColumnSpec> log_specs(const RateLogColumns& columns) {
  if (!columns.temperature_c.empty() && !columns.temp_v.empty())
    throw InputError("temperature_c", "give a temperature column in deg C or a TEMP column in volts, not both");
  if (!columns.temp_v.empty() && !(columns.temp_output && columns.temp_output->v_per_k != 0.0))
    throw InputError("temp_v", "converting TEMP volts to deg C needs the part's temp_output figures (Eq. 1.15)");
  std::vector<CsvColumnSpec> specs = {{columns.time, true, false, csv_max_abs},
                                      {columns.rate, true, false, csv_max_abs},
                                      {columns.voltage, true, false, csv_max_abs}};
  const std::string& temp_column = columns.temperature_c.empty() ? columns.temp_v : columns.temperature_c;
  if (!temp_column.empty()) specs.push_back({temp_column, true, false, csv_max_abs});
  return specs;
}

RateLog log_of(CsvData csv, const std::string& path, const RateLogColumns& columns) {
  const std::string& temp_column = columns.temperature_c.empty() ? columns.temp_v : columns.temperature_c;
  RateLog log;
  log.origin = path;
  log.time_s = std::move(csv.numbers[0]);
  log.rate_dps = std::move(csv.numbers[1]);
  log.output_v = std::move(csv.numbers[2]);
  if (!temp_column.empty()) {
    log.temperature_c = std::move(csv.numbers[3]);
    if (!columns.temp_v.empty())  // the part's TEMP output, Eq. 1.15 solved for T
      for (double& t : log.temperature_c) t = temp_from_output_c(*columns.temp_output, t);
    for (std::size_t i = 0; i < log.temperature_c.size(); ++i)
      if (!(log.temperature_c[i] >= -273.15))
        throw InputError(Location{.file = path, .line = static_cast<long>(csv.line(i)), .column_name = temp_column},
                         format_shortest(log.temperature_c[i]) + " deg C is below absolute zero (-273.15 deg C)" +
                         (columns.temp_v.empty() ? "" : " after the TEMP conversion (Eq. 1.15)"));
  }
  log.line.resize(csv.rows());
  for (std::size_t i = 0; i < csv.rows(); ++i) {
    log.line[i] = csv.line(i);
    if (i > 0 && !(log.time_s[i] > log.time_s[i - 1]))
      throw InputError(Location{.file = path, .line = static_cast<long>(log.line[i]), .column_name = columns.time},
                       "time " +
                       format_shortest(log.time_s[i]) + " s does not increase (line " + std::to_string(log.line[i - 1]) +
                       " has " + format_shortest(log.time_s[i - 1]) + " s): a repeated or backward time stamp");
  }
  return log;
}

}  // namespace

RateLog read_rate_log(const std::string& path, const RateLogColumns& columns) {
  const auto specs = log_specs(columns);
  return log_of(read_csv(path, specs), path, columns);
}

RateLog parse_rate_log(std::string_view text, const std::string& origin, const RateLogColumns& columns) {
  const auto specs = log_specs(columns);
  return log_of(parse_csv(text, origin, specs), origin, columns);
}

namespace {

void check_options(const PlateauCutOptions& o) {
  if (!(o.rate_tolerance_dps > 0.0) || !std::isfinite(o.rate_tolerance_dps))
    throw InputError("rate_tolerance_dps", "must be > 0 deg/s, got " + format_shortest(o.rate_tolerance_dps));
  if (!(o.settle_s >= 0.0) || !std::isfinite(o.settle_s))
    throw InputError("settle_s", "must be >= 0 s, got " + format_shortest(o.settle_s));
  if (!(o.interval_s > 0.0) || !std::isfinite(o.interval_s))
    throw InputError("interval_s", "must be > 0 s, got " + format_shortest(o.interval_s));
  if (!(o.window_s >= 0.0) || !(o.window_s <= o.interval_s))
    throw InputError("window_s", "must be in [0, interval_s] (0: the whole interval), got " + format_shortest(o.window_s));
}

// The readings of the plateau of samples [first, last]: windows [t0 + k·interval, t0 + k·interval
// + window) with t0 = its first time + settle, as many as end before its last sample (Eq. 5.15).
void cut_one(const RateLog& log, std::size_t first, std::size_t last, const PlateauCutOptions& o, LogCut& cut) {
  const double window = o.window_s > 0.0 ? o.window_s : o.interval_s;
  const double t0 = log.time_s[first] + o.settle_s;
  LogPlateau p;
  p.group = static_cast<int>(cut.plateaus.size()) + 1;
  p.start_s = log.time_s[first];
  p.end_s = log.time_s[last];
  const std::string label = std::to_string(p.group);
  std::size_t i = first;
  const bool temp = !log.temperature_c.empty();
  double sum_rate = 0.0, sum_v = 0.0, sum_vv = 0.0, sum_t = 0.0;
  // k counts windows in a double (an int overflowed at 2^31 windows and never ended); an empty
  // window jumps to the one holding the next sample, so the loop runs at most once per sample.
  for (double k = 0.0;; k += 1.0) {
    double a = t0 + k * o.interval_s, b = a + window;
    if (b > log.time_s[last]) break;
    while (i <= last && log.time_s[i] < a) ++i;
    if (i <= last && !(log.time_s[i] < b)) {
      const double next = std::floor((log.time_s[i] - t0) / o.interval_s);
      if (next > k) {
        k = next;
        a = t0 + k * o.interval_s;
        b = a + window;
        if (b > log.time_s[last]) break;
      }
    }
    double sr = 0.0, sv = 0.0, st = 0.0;
    std::size_t n = 0, j = i;
    for (; j <= last && log.time_s[j] < b; ++j, ++n) {
      sr += log.rate_dps[j];
      sv += log.output_v[j];
      if (temp) st += log.temperature_c[j];
    }
    if (n == 0) continue;  // a gap in the log: no sample in this window
    Reading r;
    r.group = label;
    r.rate_ref_dps = sr / static_cast<double>(n);
    r.output_v = sv / static_cast<double>(n);
    r.time_s = 0.5 * (a + b);
    r.line = log.line[i];
    if (temp) {
      r.temperature_c = st / static_cast<double>(n);
      sum_t += *r.temperature_c;
    }
    cut.readings.list.push_back(r);
    ++p.readings;
    sum_rate += r.rate_ref_dps;
    sum_v += r.output_v;
    sum_vv += r.output_v * r.output_v;
  }
  if (p.readings == 0) {
    // A run the table held for at least the settling but too briefly for one reading: say so. The
    // short runs of a transition (ramp samples) are shorter than the settling and pass silently.
    if (p.end_s - p.start_s >= o.settle_s && p.end_s > p.start_s)
      cut.warnings.push_back("the plateau at " + format_shortest(log.rate_dps[first]) + " deg/s from " +
                             format_shortest(p.start_s) + " to " + format_shortest(p.end_s) +
                             " s is too short for a reading after the settling; left out");
    return;
  }
  const double n = static_cast<double>(p.readings);
  p.rate_dps = sum_rate / n;
  p.mean_v = sum_v / n;
  if (temp) p.temperature_c = sum_t / n;
  p.std_v = p.readings > 1 ? std::sqrt(std::max(0.0, (sum_vv - n * p.mean_v * p.mean_v) / (n - 1.0))) : 0.0;
  cut.plateaus.push_back(p);
}

}  // namespace

double default_log_settle_s(const Chain& chain) {
  return 5.0 * step_response(chain, 100.0).analytic.settling_time_s;  // Eq. 5.15
}

LogCut cut_runs(const RateLog& log, const std::vector<SampleRun>& runs, const PlateauCutOptions& o) {
  check_options(o);
  // A reading averages samples: an interval shorter than the log's sample step would make each
  // sample a reading of its own (or none), which is not a cut. The median step, so one gap
  // does not set it.
  if (log.time_s.size() >= 2) {
    std::vector<double> steps(log.time_s.size() - 1);
    for (std::size_t i = 1; i < log.time_s.size(); ++i) steps[i - 1] = log.time_s[i] - log.time_s[i - 1];
    std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
    const double step = steps[steps.size() / 2];
    char step_text[32];
    std::snprintf(step_text, sizeof step_text, "%.6g", step);  // 0.1, not 0.09999999999999987
    if (o.interval_s < step)
      throw InputError("interval_s", "must be at least the log's sample step (" + std::string(step_text) +
                                         " s) so that a reading averages samples, got " + format_shortest(o.interval_s) +
                                         " s");
  }
  LogCut cut;
  cut.readings.origin = log.origin;
  for (const SampleRun& r : runs) {
    if (!(r.first <= r.last && r.last < log.time_s.size()))
      throw InputError("runs", "samples " + std::to_string(r.first) + " to " + std::to_string(r.last) +
                                   " are not a run of the log's " + std::to_string(log.time_s.size()));
    cut_one(log, r.first, r.last, o, cut);
  }
  return cut;
}

LogCut cut_plateaus(const RateLog& log, const PlateauCutOptions& o) {
  std::vector<SampleRun> runs;
  const std::size_t n = log.time_s.size();
  std::size_t first = 0;
  for (std::size_t i = 1; i <= n; ++i) {
    if (i < n && std::abs(log.rate_dps[i] - log.rate_dps[first]) <= o.rate_tolerance_dps) continue;
    runs.push_back({first, i - 1});
    first = i;
  }
  LogCut cut = cut_runs(log, runs, o);
  if (cut.plateaus.empty())
    throw InputError("rate_tolerance_dps",
                     log.origin + ": no plateau holds its rate (within " + format_shortest(o.rate_tolerance_dps) +
                         " deg/s) for the settling (" + format_shortest(o.settle_s) + " s) and one reading (" +
                         format_shortest(o.window_s > 0.0 ? o.window_s : o.interval_s) +
                         " s): a wider rate tolerance, or a shorter settling or interval, may find them");
  return cut;
}

}  // namespace gyrochain
