// The Allan analysis of a recorded column (allan_record.hpp): the one path from a CSV column to
// an AllanResult, shared by `gyrochain allan` and the report's --allan-data.
#include "gyrochain/allan_record.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>

#include "gyrochain/chain.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/readings.hpp"

namespace gyrochain {

namespace {

// The sample rate: the given one, checked against the time column when the file has one, or the
// time column's (Eq. 6.11).
double sample_rate(const AllanRecordRequest& q, const RateRecord& rec, AllanRecord& out) {
  if (q.sample_rate_hz == 0.0) {
    if (!rec.sample_rate_hz)
      throw InputError("sample_rate_hz", "give the sample rate, or a time column (" +
                                             (q.time_column.empty() ? std::string("time_s") : q.time_column) + ") in " +
                                             q.path);
    out.fs_source = FsSource::time_column;
    return *rec.sample_rate_hz;
  }
  const double fs = q.sample_rate_hz;
  if (!(fs > 0.0) || !std::isfinite(fs))
    throw InputError("sample_rate_hz", fmt::format("the sample rate must be positive and finite, got {:g}", fs));
  out.fs_source = FsSource::given;
  if (rec.sample_rate_hz) {
    if (std::abs(fs / *rec.sample_rate_hz - 1.0) > 0.01)
      throw InputError("sample_rate_hz",
                       fmt::format("{:g} Hz differs by more than 1 % from the {:.6g} Hz of the time column {} in {}", fs,
                                   *rec.sample_rate_hz, rec.time_column, q.path));
    out.fs_source = FsSource::given_checked;
  }
  return fs;
}

// allan_deviation_in_place on q's tau grid (per_decade, or taus when they are not octaves) and threads.
AllanResult allan_in_place(const AllanRecordRequest& q, std::vector<double>& y, double fs) {
  return q.taus.kind == AllanTaus::Kind::octave ? allan_deviation_in_place(y, fs, q.per_decade, q.response, q.threads)
                                                : allan_deviation_in_place(y, fs, q.taus, q.response, q.threads);
}

}  // namespace

AllanRecord allan_of_record(const AllanRecordRequest& q) {
  AllanRecord out;
  const std::string time_column = q.time_column.empty() ? "time_s" : q.time_column;
  RateRecord rec = q.text ? parse_rate_record(*q.text, q.path, q.column, time_column, !q.time_column.empty())
                          : read_rate_record(q.path, q.column, time_column, !q.time_column.empty());
  out.sample_rate_hz = sample_rate(q, rec, out);
  out.time_column = rec.time_column;
  out.fs_from_time_hz = rec.sample_rate_hz;
  std::vector<double>& y = rec.samples;
  if (y.size() < 3)
    throw InputError(q.path + ": column \"" + q.column + "\" has " + std::to_string(y.size()) +
                     " samples; the Allan deviation needs at least 3");
  apply_conversion(q.conversion, y);
  // The samples are not needed afterwards: their array becomes the cumulative sums.
  out.result = allan_in_place(q, y, out.sample_rate_hz);
  return out;
}

void set_up_by_design(AllanRecordRequest& q, const Chain& chain, const RateConversion& volts, bool codes) {
  const Design& d = chain.design();
  if (codes && !d.simulation.adc)
    throw InputError("codes", "the design " + d.file + " has no ADC (simulation.adc), so its codes have no volts");
  q.conversion = codes ? codes_through_adc(*d.simulation.adc, volts) : volts;
  q.response.poles_rad_s = chain.transfer().poles();
}

void set_up_by_design(AllanRecordRequest& q, const Chain& chain, const ChainSummary& s, bool codes) {
  set_up_by_design(q, chain, volts_by_design(s.sensitivity_v_per_dps, s.null_v), codes);
}

namespace {

// N, B or K over the axes (`of` picks it): the largest and the mean of those that identify it.
template <class Pick>
ImuTermSummary summary_of(const std::vector<ImuAxisAllan>& axes, Pick of) {
  ImuTermSummary t;
  double sum = 0.0;
  for (const ImuAxisAllan& a : axes) {
    const std::optional<double> v = of(a.record.result);
    if (!v) continue;
    t.worst = t.worst ? std::max(*t.worst, *v) : *v;
    sum += *v;
    ++t.axes;
  }
  if (t.axes > 0) t.mean = sum / static_cast<double>(t.axes);
  return t;
}

}  // namespace

ImuAllan allan_of_imu_log(const AllanRecordRequest& q) {
  ImuLog log = q.text ? parse_imu_log(std::string(*q.text), q.path) : read_imu_log(q.path);
  ImuAllan out;
  out.format = log.format;
  if (!q.column.empty()) {
    std::string names;
    bool found = false;
    for (const ImuAxis& a : log.gyro) {
      names += (names.empty() ? "" : ", ") + to_string(a.axis) + " or \"" + a.column + "\"";
      found = found || to_string(a.axis) == q.column || a.column == q.column;
    }
    if (!found)
      throw InputError("column", "\"" + q.column + "\" is not a gyro axis of the " + to_string(log.format) + " log " +
                                     q.path + " (one of: " + names + ")");
  }
  // Eq. 6.11 as for a time column: the log's stamps give the rate, or check the given one.
  RateRecord stamps;
  stamps.time_column = log.format == ImuLogFormat::euroc ? "#timestamp [ns]" : "timestamp";
  stamps.sample_rate_hz = log.sample_rate_hz;
  for (ImuAxis& a : log.gyro) {
    if (!q.column.empty() && to_string(a.axis) != q.column && a.column != q.column) continue;
    ImuAxisAllan axis{a.axis, a.column, {}};
    AllanRecordRequest one = q;
    one.time_column = stamps.time_column;
    axis.record.sample_rate_hz = sample_rate(one, stamps, axis.record);
    axis.record.time_column = stamps.time_column;
    axis.record.fs_from_time_hz = log.sample_rate_hz;
    axis.record.result = allan_in_place(q, a.rate_dps, axis.record.sample_rate_hz);
    out.axes.push_back(std::move(axis));
  }
  out.arw = summary_of(out.axes, [](const AllanResult& r) { return r.arw; });
  out.bias_instability = summary_of(out.axes, [](const AllanResult& r) { return r.bias_instability; });
  out.rrw = summary_of(out.axes, [](const AllanResult& r) { return r.rrw; });
  return out;
}

}  // namespace gyrochain
