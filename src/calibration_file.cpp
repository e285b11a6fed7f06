// The calibration file's writer and reader: nlohmann_json stays in this file.
// GCC 12 reports -Warray-bounds inside nlohmann (JSON_DIAGNOSTICS) on the string members built
// here, a false positive (as in json_reader.cpp); off for this file.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Warray-bounds"
#endif
#include "gyrochain/calibration_file.hpp"

#include <cctype>

#include <nlohmann/json.hpp>

#include "calibration_file_json.hpp"

#include "gyrochain/design.hpp"
#include "gyrochain/export.hpp"
#include "json_reader.hpp"
#include "text_file.hpp"
#include "gyrochain/units.hpp"

namespace gyrochain {

namespace {

nlohmann::json nullable(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

// A sensitivity (V per deg/s) as the file writes every sensitivity: in mV/(deg/s).
nlohmann::json mv_or_null(const std::optional<double>& v_per_dps) {
  return v_per_dps ? nlohmann::json(to_mv_per_dps(*v_per_dps)) : nlohmann::json(nullptr);
}

nlohmann::json interval(const std::optional<std::array<double, 2>>& ci) {
  return ci ? nlohmann::json::array({(*ci)[0], (*ci)[1]}) : nlohmann::json(nullptr);
}

nlohmann::json groups_json(const Calibration& c) {
  nlohmann::json groups = nlohmann::json::array();
  for (const auto& g : c.groups)
    groups.push_back({{"group", g.label},
                      {"rate_dps", g.rate_dps},
                      {"count", g.count},
                      {"mean_v", g.mean_v},
                      {"std_v", nullable(g.std_v)},
                      {"sensitivity_mv_per_dps", nullable(g.sensitivity_mv_per_dps)},
                      {"slope_dps_per_v", nullable(g.slope_dps_per_v)}});
  return groups;
}

nlohmann::json errors_json(const Calibration& c) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& e : c.errors)
    rows.push_back({{"line", e.line},
                    {"rate_ref_dps", e.rate_ref_dps},
                    {"v", e.v},
                    {"group_dps", nullable(e.group_dps)},
                    {"group_percent", nullable(e.percent(e.group_dps))},
                    {"mean_dps", e.mean_dps},
                    {"mean_percent", nullable(e.percent(e.mean_dps))},
                    {"fit_dps", e.fit_dps},
                    {"fit_percent", nullable(e.percent(e.fit_dps))}});
  return {{"group_max_percent", c.group_max_percent}, {"mean_max_percent", c.mean_max_percent},
          {"fit_max_percent", c.fit_max_percent},     {"group_max_dps", c.group_max_dps},
          {"mean_max_dps", c.mean_max_dps},           {"fit_max_dps", c.fit_max_dps},
          {"readings", std::move(rows)}};
}

// The "temperature" section: the fit's coefficients in the file's units (mV/(deg/s) for the
// sensitivity), and the equation that applies them (Eq. 5.18).
nlohmann::json temperature_json(const TempCalibration& t, const std::string& source) {
  // `scale` turns the fit's unit into the printed one (V to mV for the sensitivity).
  auto coefficients = [](const std::vector<TempCoefficient>& c, double scale) {
    nlohmann::json j = nlohmann::json::array();
    for (const TempCoefficient& k : c)
    {
      nlohmann::json e;
      e["value"] = k.value * scale;
      e["stderr"] = k.stderr_value * scale;
      e["ci95"] = std::vector<double>{k.ci95[0] * scale, k.ci95[1] * scale};
      j.push_back(e);
    }
    return j;
  };
  nlohmann::json j;
  j["model"] = to_string(t.model);
  j["source"] = source;
  j["reference_c"] = t.reference_c;
  j["readings"] = t.readings;
  j["dof"] = t.dof;
  j["temperature_min_c"] = t.temperature_min_c;
  j["temperature_max_c"] = t.temperature_max_c;
  j["equation"] =
      "dT = T - reference_c; null_v(T) = sum null_v[k] dT^k; sensitivity_mv_per_dps(T) = "
      "sum sensitivity_mv_per_dps[k] dT^k; rate_dps = 1000 (V - null_v(T)) / sensitivity_mv_per_dps(T)";
  j["null_v"] = coefficients(t.null_v, 1.0);
  j["sensitivity_mv_per_dps"] = coefficients(t.sensitivity_v_per_dps, to_mv_per_dps(1.0));
  j["residual_rms_before_v"] = t.residual_rms_before_v;
  j["residual_rms_before_dps"] = t.residual_rms_before_dps;
  j["residual_rms_after_v"] = t.residual_rms_after_v;
  j["residual_rms_after_dps"] = t.residual_rms_after_dps;
  return j;
}

}  // namespace

std::string temperature_source(const TemperatureSection& t) {
  return t.kind == TemperatureColumn::temp_volts ? "column " + t.column + " (TEMP, V) through Eq. 1.15"
                                                 : "column " + t.column + " (deg C)";
}

namespace detail {

nlohmann::json calibration_file_object(const Calibration& c, const std::optional<TemperatureSection>& temperature) {
  nlohmann::json j;
  j["readings"] = c.readings;
  j["null_v"] = c.null_v;
  j["null_source"] = to_string(c.null_source);
  j["null_stderr_v"] = nullable(c.null_stderr_v);
  j["groups"] = groups_json(c);
  j["mean_sensitivity_mv_per_dps"] = c.mean_sensitivity_mv_per_dps;
  j["mean_slope_dps_per_v"] = c.mean_slope_dps_per_v;
  j["fit"] = {{"slope_dps_per_v", c.fit.slope},
              {"intercept_dps", c.fit.intercept},
              {"slope_stderr_dps_per_v", nullable(c.fit.slope_stderr)},
              {"intercept_stderr_dps", nullable(c.fit.intercept_stderr)},
              {"slope_ci95", interval(c.fit.slope_ci95)},
              {"intercept_ci95", interval(c.fit.intercept_ci95)},
              {"r", c.fit.r},
              {"r2", c.fit.r2},
              {"residual_rms_dps", c.fit.residual_rms}};
  j["inverse_fit"] = {{"sensitivity_mv_per_dps", to_mv_per_dps(c.inverse_fit.slope)},
                      {"sensitivity_stderr_mv_per_dps", mv_or_null(c.inverse_fit.slope_stderr)},
                      {"offset_v", c.inverse_offset_abs_v},
                      {"offset_from_null_v", c.inverse_fit.intercept},
                      {"offset_stderr_v", nullable(c.inverse_fit.intercept_stderr)},
                      {"residual_rms_v", c.inverse_fit.residual_rms}};
  j["errors"] = errors_json(c);
  j["full_scale_dps"] = c.full_scale_dps;
  j["nonlinearity_percent_fs"] = c.nonlinearity_percent_fs;
  j["asymmetry_percent"] = nullable(c.asymmetry_percent);
  j["sensitivity_pos_mv_per_dps"] = mv_or_null(c.sensitivity_pos_v_per_dps);
  j["sensitivity_neg_mv_per_dps"] = mv_or_null(c.sensitivity_neg_v_per_dps);
  nlohmann::json rejected = nlohmann::json::array();
  for (const auto& r : c.rejected)
    rejected.push_back(
        {{"line", r.line}, {"rate_ref_dps", r.rate_ref_dps}, {"output_v", r.output_v}, {"reason", r.reason}});
  j["rejected"] = std::move(rejected);
  j["warnings"] = c.warnings;
  if (temperature) j["temperature"] = temperature_json(temperature->fit, temperature_source(*temperature));
  return j;
}

}  // namespace detail

std::string calibration_file_json(const Calibration& c) { return detail::calibration_file_object(c).dump(2) + "\n"; }

std::string calibration_file_json(const Calibration& c, const std::optional<TemperatureSection>& temperature) {
  return detail::calibration_file_object(c, temperature).dump(2) + "\n";
}

namespace {

// A calibration file's JSON object. Another file given as one (readings CSV, a design, a part)
// is named for what it is, not a JSON parser's or reader's complaint about it.
nlohmann::json calibration_root(const std::string& text, const std::string& path) {
  const std::string what = ": not a calibration file (the JSON object `gyrochain calibrate READINGS --out FILE` writes)";
  std::size_t i = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  if (i == text.size() || text[i] != '{') {
    const std::string first = text.substr(i, text.find_first_of("\r\n", i) - i);
    throw InputError(path + what +
                     (first.find(',') != std::string::npos || first.find('\t') != std::string::npos
                          ? ": it reads as a CSV table; calibrate it first, `gyrochain calibrate " + path +
                                " --out cal.json`, and give cal.json"
                          : "; give the file calibrate --out wrote"));
  }
  nlohmann::json root = detail::parse_json_text(text, path);
  const bool part = root.is_object() && (root.contains("internal") || root.contains("sensitivity_mv_per_dps"));
  const bool design = root.is_object() && (root.contains("part") || root.contains("stages") || root.contains("external"));
  if (root.is_object() && !root.contains("fit") && (part || design || !root.contains("null_v"))) {
    throw InputError(path + what + (part     ? ": it is a part file"
                                    : design ? ": it is a design file"
                                             : ": it has neither \"fit\" nor \"null_v\"") +
                     "; give the file calibrate --out wrote");
  }
  return root;
}

}  // namespace

CalibrationSummary load_calibration_summary(const std::string& path) {
  return parse_calibration_summary(read_text_file(path), path);
}

CalibrationSummary parse_calibration_summary(const std::string& text, const std::string& path) {
  const nlohmann::json root = calibration_root(text, path);
  const detail::JsonReader r(root, path, "");
  // Strict like every other file: a misspelt key must not leave a figure out unnoticed. The keys
  // are calibration_file_json's, with its "temperature" (a temperature fit) and the CLI's "log"
  // (calibrate --log --json).
  r.allow_only({"readings", "null_v", "null_source", "null_stderr_v", "groups", "mean_sensitivity_mv_per_dps",
                "mean_slope_dps_per_v", "fit", "inverse_fit", "errors", "full_scale_dps", "nonlinearity_percent_fs",
                "asymmetry_percent", "sensitivity_pos_mv_per_dps", "sensitivity_neg_mv_per_dps", "rejected",
                "warnings", "temperature", "log"});
  CalibrationSummary c;
  c.file = path;
  const detail::Range volts = detail::Range::closed(-1000.0, 1000.0);
  c.null_v = r.number("null_v", Unit::volt, volts);
  c.mean_sensitivity_mv_per_dps =
      r.number("mean_sensitivity_mv_per_dps", Unit::none, detail::Range::positive(1e6));
  const detail::JsonReader fit = r.object("fit");
  fit.allow_only({"slope_dps_per_v", "intercept_dps", "slope_stderr_dps_per_v", "intercept_stderr_dps", "slope_ci95",
                  "intercept_ci95", "r", "r2", "residual_rms_dps"});
  c.slope_dps_per_v = fit.number("slope_dps_per_v", Unit::none, detail::Range::positive(1e9));
  c.intercept_dps = fit.number("intercept_dps", Unit::none, detail::Range::closed(-1e9, 1e9));
  if (fit.has("slope_stderr_dps_per_v"))
    c.slope_stderr_dps_per_v =
        fit.number("slope_stderr_dps_per_v", Unit::none, detail::Range::non_negative(1e9));
  return c;
}

std::optional<CalibrationTemperature> load_calibration_temperature(const std::string& path) {
  const std::string text = read_text_file(path);
  const nlohmann::json root = calibration_root(text, path);
  const detail::JsonReader r(root, path, "");
  if (!r.has("temperature")) return std::nullopt;
  const detail::JsonReader t = r.object("temperature");
  CalibrationTemperature tc;
  const std::string model = t.string("model");
  try {
    tc.model = parse_temp_model(model);
  } catch (const InputError&) {
    t.fail("model", "must be \"linear\" or \"quadratic\", got \"" + model + "\"");
  }
  tc.reference_c = t.number("reference_c", Unit::none, detail::Range::closed(-273.15, 1000.0));
  tc.temperature_min_c = t.number("temperature_min_c", Unit::none, detail::Range::closed(-273.15, 1000.0));
  tc.temperature_max_c = t.number("temperature_max_c", Unit::none, detail::Range::closed(-273.15, 1000.0));
  const std::size_t terms = tc.model == TempModel::linear ? 2 : 3;
  // Each coefficient is {"value": ...}; the sensitivity's are in mV/(deg/s) per K^k.
  auto coefficients = [&](const char* key, double to_si) {
    const nlohmann::json& a = t.array(key);
    if (a.size() != terms)
      t.fail(key, "must hold " + std::to_string(terms) + " coefficients for the " + to_string(tc.model) + " model, got " +
                      std::to_string(a.size()));
    std::vector<double> out;
    for (std::size_t k = 0; k < a.size(); ++k) {
      const detail::JsonReader e(a[k], path, t.pointer(key) + "/" + std::to_string(k));
      out.push_back(e.number("value", Unit::none, detail::Range::closed(-1e9, 1e9)) * to_si);
    }
    return out;
  };
  tc.null_v = coefficients("null_v", 1.0);
  tc.sensitivity_v_per_dps = coefficients("sensitivity_mv_per_dps", 1e-3);
  if (!(tc.sensitivity_v_per_dps[0] != 0.0)) t.fail("sensitivity_mv_per_dps", "the constant term must be nonzero");
  return tc;
}

}  // namespace gyrochain
