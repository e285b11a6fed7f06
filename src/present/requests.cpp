// The checked arguments and flag-named runs of cout, rnull and range (see requests.hpp).
#include "present/requests.hpp"

#include "gyrochain/error.hpp"

namespace gyrochain::present {

double flag_value(const std::string& flag, const std::string& text, Unit unit) {
  try {
    return parse_value(text, unit);
  } catch (const InputError& e) {
    throw InputError(flag + ": " + e.what());
  }
}

std::vector<std::string> split_colon(const std::string& flag, const std::string& text, std::size_t parts) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto pos = text.find(':', start);
    out.push_back(text.substr(start, pos == std::string::npos ? std::string::npos : pos - start));
    if (pos == std::string::npos) break;
    start = pos + 1;
  }
  if (out.size() != parts) {
    std::string form;
    for (std::size_t i = 0; i < parts; ++i) {
      if (i) form += ':';
      form += static_cast<char>('A' + i);
    }
    throw InputError(flag + ": expected " + form + ", got \"" + text + "\"");
  }
  return out;
}

ESeries series_arg(const std::string& text) {
  try {
    return parse_eseries(text);
  } catch (const InputError& e) {
    throw InputError(std::string("--series: ") + e.what());
  }
}

double cout_bandwidth_arg(const std::string& text) {
  const double target = flag_value("--bandwidth", text, Unit::hertz);
  if (!(target > 0.0)) throw InputError("--bandwidth: must be > 0 Hz, got " + text);
  return target;
}

CoutDesign run_cout(const Design& design, double target_hz, ESeries series) {
  try {
    return design_cout(design, target_hz, series);
  } catch (const InputError& e) {
    throw InputError(std::string("--bandwidth: ") + e.what());
  }
}

void rnull_range_arg(RnullRequest& q, const std::string& range_text) {
  const auto parts = split_colon("--range", range_text, 2);
  q.range_min_dps = flag_value("--range", parts[0], Unit::dps);
  q.range_max_dps = flag_value("--range", parts[1], Unit::dps);
  if (!(*q.range_min_dps < *q.range_max_dps)) throw InputError("--range: MIN must be below MAX, got " + range_text);
  if (*q.range_min_dps > 0.0 || *q.range_max_dps < 0.0)
    throw InputError("--range: must contain 0 deg/s (the null is the output at rest), got " + range_text);
}

RnullDesign run_rnull(const Design& design, const RnullRequest& q) {
  RnullDesign r;
  try {
    r = design_rnull(design, q);
  } catch (const InputError& e) {
    if (e.parameter() != "range_dps") throw;
    throw InputError("--range: " + e.detail() + "; --force designs it anyway");
  }
  return r;
}

void range_rext_arg(RangeRequest& q, const std::string& text) {
  q.rext_ohm = flag_value("--rext", text, Unit::ohm);
  if (!(*q.rext_ohm > 0.0)) throw InputError("--rext: must be > 0 ohm, got " + text);
}

void range_full_scale_arg(RangeRequest& q, const std::string& text) {
  q.full_scale_dps = flag_value("--full-scale", text, Unit::dps);
  if (!(*q.full_scale_dps > 0.0)) throw InputError("--full-scale: must be > 0 deg/s, got " + text);
}

RangeDesign run_range(const Design& design, const RangeRequest& q) {
  RangeDesign r;
  try {
    r = design_range(design, q);
  } catch (const InputError& e) {
    if (e.parameter() == "rext_ohm" || e.parameter() == "full_scale_dps")  // the refusals (Eq. 1.11)
      throw InputError((e.parameter() == "rext_ohm" ? "--rext: " : "--full-scale: ") + e.detail() +
                       "; --force fits it anyway");
    throw InputError((q.full_scale_dps ? "--full-scale: " : "--rext: ") + std::string(e.what()));
  }
  return r;
}

}  // namespace gyrochain::present
