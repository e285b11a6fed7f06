// The JSON of an Allan analysis (`gyrochain allan --json`, report.json's "allan", the Python
// module's allan()): the curve, the noise terms with their intervals, and the record's conversion.
#include <cmath>
#include <numbers>

#include "json_out.hpp"
#include "gyrochain/adc_budget.hpp"
#include "gyrochain/noise.hpp"
#include "gyrochain/units.hpp"

namespace gyrochain::present {

namespace {

// A figure per sqrt(s) in the same unit per sqrt(h), when there is one (noise.hpp).
std::optional<double> per_rt_h(const std::optional<double>& v) {
  return v ? std::optional<double>(per_rt_s_to_per_rt_h(*v)) : std::nullopt;
}

// One noise term as JSON: value, interval, significance, and the reason when it is not identified.
nlohmann::json term_json(const AllanTerm& t, const char* unit, double to_unit = 1.0) {
  const auto scaled = [&](const std::optional<double>& v) {
    return v ? nlohmann::json(*v * to_unit) : nlohmann::json();
  };
  nlohmann::json j;
  j["unit"] = unit;
  j["value"] = scaled(t.value);
  j["low"] = scaled(t.low);
  j["high"] = scaled(t.high);
  j["significance"] = t.significance;
  j["reason"] = t.reason.empty() ? nlohmann::json() : nlohmann::json(t.reason);
  return j;
}

nlohmann::json allan_terms_json(const AllanResult& r) {
  nlohmann::json j;
  j["Q"] = term_json(r.quantization, "deg");
  j["N"] = term_json(r.arw_term, "deg/s/sqrt(s)");
  j["B"] = term_json(r.bias_term, "deg/s");
  j["B_dph"] = term_json(r.bias_term, "deg/h", 3600.0);
  j["K"] = term_json(r.rrw_term, "deg/s/sqrt(s)");
  j["R"] = term_json(r.rate_ramp, "deg/s/s");
  return j;
}

}  // namespace

nlohmann::json allan_json(const AllanResult& r, const std::string& column) {
  // Eq. 6.9: N in deg/sqrt(h) is 60·N; the vendors' "n·60" uses the one-sided density n = sqrt(2)·N.
  const auto arw_h = per_rt_h(r.arw);
  const auto n60 = per_rt_h(r.noise_density);
  nlohmann::json j;
  j["column"] = column;
  j["samples"] = r.samples;
  j["fs_hz"] = r.fs_hz;
  j["ci_level"] = r.ci_level;
  j["ci_method"] = "chi-squared, Greenhall's equivalent degrees of freedom of the noise identified at each tau (lag-1 autocorrelation or B1), or of the fitted model's mixture at a crossover (Greenhall and Riley 2003)";
  j["arw_dps_per_rt_s"] = nullable(r.arw);
  j["arw_deg_per_rt_h"] = nullable(arw_h);
  j["noise_density_dps_per_rthz"] = nullable(r.noise_density);
  j["noise_density_x60_deg_per_rt_h"] = nullable(n60);
  j["bias_instability_dps"] = nullable(r.bias_instability);
  j["bias_instability_dph"] = nullable(r.bias_instability ? std::optional<double>(*r.bias_instability * 3600.0)
                                                          : std::nullopt);
  j["adev_min_dps"] = nullable(r.adev_min);
  j["bias_instability_tau_s"] = nullable(r.bias_instability_tau_s);
  j["rrw_dps_per_rt_s"] = nullable(r.rrw);
  j["quantization_deg"] = nullable(r.quantization.value);
  j["rate_ramp_dps_per_s"] = nullable(r.rate_ramp.value);
  j["terms"] = allan_terms_json(r);
  j["significance"] = r.significance;
  j["min_fit_tau_s"] = r.min_fit_tau_s;
  j["min_fit_tau_source"] = to_string(r.min_fit_tau_source);
  j["white_shape_limit"] = r.white_shape_limit;
  nlohmann::json pts = nlohmann::json::array();
  for (const auto& p : r.points) {
    // Key by key rather than from an initializer list, which trips a GCC 12 -Warray-bounds
    // false positive inside nlohmann's JSON_DIAGNOSTICS code.
    nlohmann::json pt;
    pt["tau_s"] = p.tau_s;
    pt["adev_dps"] = p.adev;
    pt["ci_low_dps"] = p.ci_low;
    pt["ci_high_dps"] = p.ci_high;
    pt["clusters"] = p.clusters;
    pt["edf"] = p.edf;
    pt["edf_noise"] = p.edf_noise;
    pt["fitted"] = p.fitted;
    pt["white_shape"] = p.white_shape;
    const bool identified = p.noise_method != NoiseMethod::none;
    pt["alpha"] = identified ? nlohmann::json(p.alpha) : nlohmann::json();
    pt["alpha_estimate"] = identified ? nlohmann::json(p.alpha_estimate) : nlohmann::json();
    pt["noise_method"] = identified ? nlohmann::json(to_string(p.noise_method)) : nlohmann::json();
    pt["noise"] = identified ? nlohmann::json(noise_type_name(p.alpha)) : nlohmann::json();
    pt["noise_term"] = p.noise_term ? nlohmann::json(to_string(*p.noise_term)) : nlohmann::json();
    pt["model_noise"] = p.model_term ? nlohmann::json(noise_term_name(*p.model_term)) : nlohmann::json();
    pt["note"] = p.note.empty() ? nlohmann::json() : nlohmann::json(p.note);
    pts.push_back(std::move(pt));
  }
  j["points"] = std::move(pts);
  j["warnings"] = r.warnings;
  return j;
}

nlohmann::json conversion_json(const RateConversion& c, const std::string& design, const std::string& calibration) {
  nlohmann::json j;
  j["method"] = to_string(c.method);
  j["input_unit"] = to_string(c.input_unit);
  j["scale_dps_per_unit"] = c.scale;
  j["offset_dps"] = c.offset_dps;
  j["design"] = design.empty() ? nlohmann::json() : nlohmann::json(design);
  j["calibration"] = calibration.empty() ? nlohmann::json() : nlohmann::json(calibration);
  j["sensitivity_mv_per_dps"] =
      c.sensitivity_v_per_dps ? nlohmann::json(to_mv_per_dps(*c.sensitivity_v_per_dps)) : nlohmann::json(nullptr);
  j["null_v"] = nullable(c.null_v);
  j["slope_dps_per_v"] = nullable(c.slope_dps_per_v);
  j["intercept_dps"] = nullable(c.intercept_dps);
  if (c.adc) {
    nlohmann::json a;
    a["bits"] = c.adc->bits;
    a["min_v"] = c.adc->min_v;
    a["max_v"] = c.adc->max_v;
    a["lsb_v"] = adc_lsb_v(*c.adc);
    j["adc"] = std::move(a);
  } else {
    j["adc"] = nullptr;
  }
  return j;
}

nlohmann::json bias_correlation_json(const BiasCorrelation& b) {
  nlohmann::json j;
  j["model"] = "first-order Gauss-Markov bias, sigma^2(tau) = N^2/tau + sigma_GM^2(tau) + K^2 tau/3 (Eq. 6.20)";
  j["correlation_time_s"] = nullable(b.correlation_time_s);
  j["low_s"] = nullable(b.low_s);
  j["high_s"] = nullable(b.high_s);
  j["interval_method"] = b.correlation_time_s ? nlohmann::json(tc_interval_method) : nlohmann::json();
  j["sigma_dps"] = nullable(b.sigma);
  j["driving_density_dps_per_rt_s"] = nullable(b.driving_density);
  j["significance"] = b.significance;
  j["points"] = b.points;
  j["reason"] = b.reason.empty() ? nlohmann::json() : nlohmann::json(b.reason);
  return j;
}

nlohmann::json allan_record_json(const AllanRecord& rec, const std::string& file, const std::string& column,
                                 nlohmann::json conversion, const std::string& response_file) {
  nlohmann::json j = allan_json(rec.result, column);
  j["file"] = file.empty() ? nlohmann::json() : nlohmann::json(file);
  j["fs_source"] = fs_source_words(rec);
  j["time_column"] = rec.time_column.empty() ? nlohmann::json() : nlohmann::json(rec.time_column);
  j["fs_from_time_hz"] = nullable(rec.fs_from_time_hz);
  j["conversion"] = std::move(conversion);
  j["response"] = response_file.empty() ? nlohmann::json() : nlohmann::json(response_file);
  j["bias_correlation"] = bias_correlation_json(fit_bias_correlation(rec.result));
  return j;
}

namespace {

// N, B and K over the axes, one side ("worst" or "mean") in allan --json's units.
nlohmann::json over_axes_json(const ImuAllan& a, bool worst) {
  const auto pick = [worst](const ImuTermSummary& t) { return nullable(worst ? t.worst : t.mean); };
  nlohmann::json j;
  j["arw_dps_per_rt_s"] = pick(a.arw);
  const std::optional<double> n = worst ? a.arw.worst : a.arw.mean;
  j["arw_deg_per_rt_h"] = nullable(per_rt_h(n));
  j["bias_instability_dps"] = pick(a.bias_instability);
  const std::optional<double> b = worst ? a.bias_instability.worst : a.bias_instability.mean;
  j["bias_instability_dph"] = nullable(b ? std::optional<double>(*b * 3600.0) : std::nullopt);
  j["rrw_dps_per_rt_s"] = pick(a.rrw);
  j["axes_identified"] = {{"arw", a.arw.axes}, {"bias_instability", a.bias_instability.axes}, {"rrw", a.rrw.axes}};
  return j;
}

}  // namespace

nlohmann::json imu_allan_json(const ImuAllan& a, const std::string& file, const std::string& response_file) {
  // The log's own unit (rad/s), read into deg/s.
  RateConversion unit;
  unit.method = ConversionMethod::log_unit;
  unit.input_unit = InputUnit::rad_per_s;
  unit.scale = 180.0 / std::numbers::pi;
  nlohmann::json axes = nlohmann::json::array();
  for (const ImuAxisAllan& x : a.axes) {
    nlohmann::json j = allan_record_json(x.record, file, x.column, conversion_json(unit, "", ""), response_file);
    j["axis"] = to_string(x.axis);
    axes.push_back(std::move(j));
  }
  nlohmann::json j;
  j["file"] = file;
  j["format"] = to_string(a.format);
  j["axes"] = std::move(axes);
  j["worst"] = over_axes_json(a, true);
  j["mean"] = over_axes_json(a, false);
  return j;
}

}  // namespace gyrochain::present
