// info's JSON: the summary of a design, its range limits and its ADC budget.
#include "json_out.hpp"
#include "rated_json.hpp"

#include "gyrochain/error.hpp"
#include "gyrochain/units.hpp"
#include "gyrochain/usable_range.hpp"

namespace gyrochain::present {

nlohmann::json limit_json(const NodeLimit& l) {
  if (l.key.empty()) return nullptr;  // no limit on that side
  return {{"node", l.node}, {"limit", limit_name(l)}, {"key", l.key}, {"limit_v", l.limit_v}};
}

std::optional<AdcBudget> adc_budget_of(const Chain& c, const ChainSummary& s, std::string& why_not) {
  why_not.clear();
  if (!c.design().simulation.adc) return std::nullopt;
  try {
    return adc_budget(c, s);
  } catch (const NumericalError& e) {
    why_not = std::string("no ADC budget: ") + e.what();
    return std::nullopt;
  }
}

nlohmann::json adc_json(const AdcBudget& b) {
  return {{"output_node", b.output_node},
          {"bits", b.adc.bits},
          {"min_v", b.adc.min_v},
          {"max_v", b.adc.max_v},
          {"sample_rate_hz", b.adc.sample_rate_hz},
          {"lsb_v", b.lsb_v},
          {"lsb_dps", b.lsb_dps},
          {"codes_per_dps", b.codes_per_dps},
          {"null_codes", b.null_codes},
          {"span_used_percent", b.span_used_percent},
          {"nyquist_hz", b.nyquist_hz},
          {"attenuation_nyquist_db", b.attenuation_nyquist_db},
          {"noise_bandwidth_in_band_hz", b.noise_bandwidth_in_band_hz},
          {"noise_bandwidth_folded_hz", b.noise_bandwidth_folded_hz},
          {"noise_in_band_dps", b.noise_in_band_dps},
          {"noise_folded_dps", b.noise_folded_dps},
          {"noise_total_dps", b.noise_total_dps},
          {"noise_total_v", b.noise_total_v},
          {"noise_rms_lsb", b.noise_rms_lsb},
          {"effective_bits", b.effective_bits}};
}

nlohmann::json info_json(const Chain& c, const ChainSummary& s) {
  const Design& d = c.design();
  nlohmann::json j;
  j["design"] = d.name;
  j["file"] = d.file;
  j["model"] = d.part.model;
  j["output_node"] = d.output;
  j["components"] = {
      {"rsen1_ohm", d.part.internal("RSEN1").value},
      {"rsen2_ohm", d.part.internal("RSEN2").value},
      {"rout_ohm", d.part.internal("ROUT").value},
      {"cmid_f", d.cmid.value},
      {"cout_f", d.cout.value},
      {"rext_ohm", d.rext ? nlohmann::json(d.rext->value) : nlohmann::json(nullptr)},
      {"rnull_ohm", d.rnull ? nlohmann::json(d.rnull->value) : nlohmann::json(nullptr)},
      {"rnull_to", d.rnull ? nlohmann::json(to_string(d.rnull_to)) : nlohmann::json(nullptr)},
  };
  j["part"] = {
      {"sensitivity_nominal_mv_per_dps", to_mv_per_dps(d.part.sensitivity_v_per_dps)},
      {"null_unadjusted_v", d.part.null_v},
      {"vref_v", d.part.vref_v},
      {"supply_v", d.part.supply_v},
      {"output_min_v", d.part.output_min_v},
      {"output_max_v", d.part.output_max_v},
      {"noise_density_dps_per_rthz", d.part.noise_density_dps_per_rthz},
      {"range_dps", d.part.range_dps},
      // The part file's key: the design supplies CMID on its pin unless f_mid is the internal pole.
      {"cmid_pin", d.part.external_mid_capacitor() != nullptr},
      {"bandwidth_limit_hz", d.part.external_mid_capacitor() ? nlohmann::json(nullptr) : nlohmann::json(d.part.bandwidth_limit_hz)},
      {"ratiometric", d.part.ratiometric},
  };
  j["vratio_v"] = rated_opt_json(d.vratio_v);
  j["opamp_supply_v"] = opamp_supply_v_of(d);
  j["sensitivity_mv_per_dps"] = to_mv_per_dps(s.sensitivity_v_per_dps);
  j["null_v"] = s.null_v;
  j["rout_eff_ohm"] = s.rout_eff_ohm;
  j["f_mid_hz"] = s.f_mid_hz;
  j["f_out_hz"] = s.f_out_hz;
  j["bandwidth_hz"] = s.bandwidth_hz;
  j["poles_hz"] = s.poles_hz;
  j["range_min_dps"] = s.range_min_dps;
  j["range_max_dps"] = s.range_max_dps;
  j["range_limit_min"] = limit_json(s.range.limit_min);
  j["range_limit_max"] = limit_json(s.range.limit_max);
  j["reference_gain_mv_per_dps"] = to_mv_per_dps(s.gain_reference.gain_v_per_dps);  // Eq. 2.7a
  j["reference_frequency_hz"] = s.gain_reference.frequency_hz;       // 0: the DC gain
  j["rated_range"] = rated_json(s.rated);          // Eq. 1.16
  // What sets each side of the usable range, in the library's words (usable_limit_text): the page
  // shows these, and composes none of its own.
  j["usable_set_by"] = {{"min", usable_limit_text(s.rated, s.range, d.part, false)},
                        {"max", usable_limit_text(s.rated, s.range, d.part, true)}};
  j["self_test"] = self_test_json(s.self_test);  // Eq. 1.14
  j["noise_bandwidth_hz"] = nullable(s.noise_bandwidth_hz);
  j["noise_rms_dps"] = nullable(s.noise_rms_dps);
  std::string why_not;
  const std::optional<AdcBudget> b = adc_budget_of(c, s, why_not);
  j["adc"] = b ? adc_json(*b) : nlohmann::json(nullptr);
  std::string why_no_budget;
  const std::optional<ErrorBudget> eb = b ? error_budget_of(c, s, why_no_budget) : std::nullopt;
  j["error_budget"] = eb ? error_budget_json(*eb) : nlohmann::json(nullptr);  // Eqs. 10.3-10.8
  j["warnings"] = s.warnings;
  if (!why_not.empty()) j["warnings"].push_back(why_not);
  if (!why_no_budget.empty()) j["warnings"].push_back(why_no_budget);
  return j;
}

}  // namespace gyrochain::present
