// The JSON of the curves and statistics: response, step and tolerance.
#include <cmath>

#include "json_out.hpp"
#include "gyrochain/units.hpp"

namespace gyrochain::present {

namespace {

nlohmann::json metrics_json(const StepMetrics& m) {
  return {{"rise_time_s", m.rise_time_s},
          {"settling_time_s", m.settling_time_s},
          {"overshoot_percent", m.overshoot_percent},
          {"delay_s", m.delay_s}};
}

nlohmann::json figure_json(const FigureStatistics& s) {
  return {{"nominal", s.nominal}, {"mean", s.mean}, {"std", s.std},   {"p01", s.p01},
          {"p50", s.p50},         {"p99", s.p99},   {"min", s.min},   {"max", s.max},
          {"worst_low", s.worst_low}, {"worst_high", s.worst_high}};
}

}  // namespace

nlohmann::json response_json(const Design& d, const std::vector<ResponsePoint>& pts) {
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& p : pts)
    arr.push_back({{"frequency_hz", p.frequency_hz},
                   {"gain_mv_per_dps", to_mv_per_dps(p.gain_v_per_dps)},
                   {"magnitude_db", p.magnitude_db},
                   {"phase_deg", p.phase_deg},
                   {"group_delay_s", p.group_delay_s}});
  return {{"design", d.name}, {"output_node", d.output}, {"points", arr}};
}

nlohmann::json step_json(const Design& d, const StepComparison& s) {
  nlohmann::json a = metrics_json(s.analytic);
  a["method"] = to_string(s.analytic_method);
  return {{"design", d.name},
          {"output_node", d.output},
          {"rate_dps", s.rate_dps},
          {"sample_rate_hz", s.sample_rate_hz},
          {"duration_s", s.duration_s},
          {"initial_v", s.initial_v},
          {"final_v", s.final_v},
          {"simulated", metrics_json(s.simulated)},
          {"analytic", a},
          {"warnings", s.warnings}};
}

nlohmann::json tolerance_json(const Design& d, const ToleranceOptions& t, const ToleranceResult& r) {
  const auto& names = tolerance_figure_names();
  nlohmann::json params = nlohmann::json::array();
  for (const auto& p : r.parameters) {
    const bool normal = p.distribution.kind == DistributionKind::normal;
    params.push_back({{"name", p.name},
                      {"nominal", p.nominal},
                      {p.absolute ? "tolerance_v" : "tolerance_percent", p.absolute ? p.half_width : p.half_width * 100.0},
                      {"distribution", to_string(p.distribution.kind)},
                      {"k_sigma", normal ? nlohmann::json(p.distribution.k_sigma) : nlohmann::json(nullptr)},
                      {p.absolute ? "sigma_v" : "sigma_percent",
                       (p.absolute ? 1.0 : 100.0) * p.half_width * deviation_sigma(p.distribution)}});
  }
  nlohmann::json figs = nlohmann::json::object();
  for (std::size_t f = 0; f < tolerance_figure_count; ++f) figs[names[f]] = figure_json(r.figures[f]);
  nlohmann::json specs = nlohmann::json::array();
  for (std::size_t i = 0; i < t.specs.size(); ++i)
    specs.push_back({{"figure", names[t.specs[i].figure]},
                     {"lo", std::isfinite(t.specs[i].lo) ? nlohmann::json(t.specs[i].lo) : nlohmann::json(nullptr)},
                     {"hi", std::isfinite(t.specs[i].hi) ? nlohmann::json(t.specs[i].hi) : nlohmann::json(nullptr)},
                     {"yield_percent", r.spec_yield_percent[i]}});
  nlohmann::json contrib = nlohmann::json::array();
  for (const auto& c : r.contributions) {
    nlohmann::json sig = nlohmann::json::object(), share = nlohmann::json::object();
    for (std::size_t f = 0; f < tolerance_figure_count; ++f) {
      sig[names[f]] = c.sigma[f];
      share[names[f]] = c.share_percent[f];
    }
    contrib.push_back({{"parameter", c.parameter}, {"sigma", sig}, {"share_percent", share}});
  }
  nlohmann::json lin = nlohmann::json::object();
  for (std::size_t f = 0; f < tolerance_figure_count; ++f) lin[names[f]] = r.linear_std[f];
  return {{"design", d.name},
          {"contributions", contrib},
          {"trim_null", r.trim_target_null_v ? nlohmann::json{{"target_null_v", *r.trim_target_null_v},
                                                               {"series", trim_series_name(r.trim_series)},
                                                               {"node", "rateout"}}
                                             : nlohmann::json(nullptr)},
          {"linear_std", lin},
          {"range_figures", "usable"},  // each trial's swing (Eq. 8.2) within its rated range (Eq. 1.16)
          {"trials", r.trials},
          {"seed", r.seed},
          {"threads", r.threads},
          {"method", to_string(r.method)},
          {"distribution", to_string(r.distribution)},
          {"corner_method", to_string(r.corner_method)},
          {"corners", r.corners},
          {"parameters", params},
          {"figures", figs},
          {"specs", specs},
          {"yield_percent", nullable(r.yield_percent)},
          {"warnings", r.warnings}};
}

}  // namespace gyrochain::present
