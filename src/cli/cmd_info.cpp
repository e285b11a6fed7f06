// `gyrochain info DESIGN`: components, sensitivity, null, poles, bandwidth, range, noise.
#include <algorithm>
#include <memory>
#include <optional>

#include <fmt/core.h>

#include "commands.hpp"
#include "common.hpp"
#include "json_out.hpp"
#include "rated.hpp"
#include "gyrochain/adc_budget.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/transfer.hpp"

namespace gyrochain::cli {

using namespace gyrochain::present;  // the presentation layer's builders (json_out.hpp)

namespace {

struct InfoOptions {
  std::string design;
  std::vector<std::string> sets;  // --set NAME=VALUE
  bool json = false;
};

std::string component_line(const char* name, const Component& c, Unit unit) {
  return fmt::format("  {:<6} {:>12}  +/-{:g} %{}\n", name, format_engineering(c.value, unit),
                     c.tolerance * 100.0, c.source.empty() ? "" : "  (" + c.source + ")");
}

std::string limit_line(const char* side, const NodeLimit& l) {
  if (l.key.empty()) return fmt::format("  {}       no limit\n", side);
  return fmt::format("  {}       {} ({} = {:.4g} V at node {})\n", side, limit_name(l), l.key, l.limit_v, l.node);
}

// The chain's swing and what sets each side (Eq. 8.2): labelled the swing, since the rated and
// usable ranges follow it (Eq. 1.16).
std::string swing_lines(const ChainRange& r) {
  return fmt::format("swing       {} (output swing or ADC span)\n", span_text(r.min_dps, r.max_dps)) +
         limit_line("min", r.limit_min) + limit_line("max", r.limit_max);
}

// The ADC budget (Eq. 8.3-8.9), rounded for reading.
std::string adc_lines(const AdcBudget& b) {
  std::string out;
  out += fmt::format("adc         {} bits on {:g} to {:g} V at {:g} Hz, at node {}\n", b.adc.bits, b.adc.min_v,
                     b.adc.max_v, b.adc.sample_rate_hz, b.output_node);
  out += fmt::format("  LSB       {} = {:.4g} deg/s ({:.4g} codes per deg/s)\n",
                     format_engineering(b.lsb_v, Unit::volt, 4), b.lsb_dps, b.codes_per_dps);
  out += fmt::format("  null      {:.1f} codes\n", b.null_codes);
  out += fmt::format("  span used {:.3g} % (the chain's range over the ADC span)\n", b.span_used_percent);
  out += fmt::format("  fs/2      {:g} Hz, {:.4g} dB below DC\n", b.nyquist_hz, b.attenuation_nyquist_db);
  out += fmt::format("  noise     {:.4g} deg/s rms in band (0 to fs/2), {:.4g} deg/s rms folded from above fs/2\n",
                     b.noise_in_band_dps, b.noise_folded_dps);
  out += fmt::format("            (white rate noise, integrated numerically to 1000 fs and beyond, Eq. 8.7)\n");
  out += fmt::format("  total     {:.4g} LSB rms; effective resolution {:.3g} bits\n", b.noise_rms_lsb,
                     b.effective_bits);
  return out;
}

void run_info(const InfoOptions& o) {
  const Design d0 = load_design_arg(o.design, o.sets);
  const Chain chain = make_chain(d0);  // the one chain: the summary and both budgets read it
  const Design& d = chain.design();
  const ChainSummary s = summarize(chain);
  if (o.json) {
    print_json(info_json(chain, s));
    return;
  }
  std::string out;
  out += fmt::format("design      {} ({}{})\n", d.name, d.part.model,
                     d.file.empty() ? "" : ", " + d.file);
  if (!d.description.empty()) out += fmt::format("            {}\n", d.description);
  out += "components\n";
  // The part's own figures (a part without CMID models RSEN1 and RSEN2 as ROUT/2, Eq. 1.12).
  for (const char* name : {"RSEN1", "RSEN2", "ROUT"})
    if (const CoreElement* e = d.part.find_core(name); e && e->value_from == CoreValue::own)
      out += component_line(name, e->component, Unit::ohm);
  if (const CoreElement* mid = chain.external_mid_capacitor())
    out += component_line(mid->name.c_str(), d.cmid, Unit::farad);
  else
    out += fmt::format("  no CMID pin: internal pole at the bandwidth limit, {:g} Hz (modelled, Eq. 1.12)\n",
                       d.part.bandwidth_limit_hz);
  out += component_line("COUT", d.cout, Unit::farad);
  out += d.rext ? component_line("REXT", *d.rext, Unit::ohm) : std::string("  REXT           none\n");
  if (d.rnull)
    out += component_line("RNULL", *d.rnull, Unit::ohm).insert(0, "") +
           fmt::format("         to {}\n", to_string(d.rnull_to));
  else
    out += "  RNULL          none\n";
  if (!d.stages.empty()) out += fmt::format("  stages: {} elements, output at node {}\n", d.stages.size(), d.output);
  if (d.vratio_v)
    out += fmt::format("VRATIO      {:g} V (ratiometric reference, apart from the supply VS {:g} V: null, sensitivity and "
                       "swing x{:.4g}, Eq. 1.13)\n",
                       *d.vratio_v, d.part.supply_v, *d.vratio_v / d.part.vratio_ref_v);
  if (std::any_of(d.stages.begin(), d.stages.end(), [](const StageElement& e) { return e.kind == StageKind::opamp; }))
    out += fmt::format("op-amps     run from 0 V and {:g} V ({})\n", opamp_supply_v_of(d),
                       d.opamp_supply_v ? "opamp_supply_v" : "the part's VS: the default; opamp_supply_v sets another");
  out += fmt::format("sensitivity {:.6g} mV/(deg/s)\n", s.sensitivity_v_per_dps * 1e3);
  out += fmt::format("null        {:.6g} V\n", s.null_v);
  out += fmt::format("ROUT'       {}\n", format_engineering(s.rout_eff_ohm, Unit::ohm, 6));
  out += fmt::format("f_mid       {:.4g} Hz ({})\n", s.f_mid_hz, chain.external_mid_capacitor() ? "CMID pole" : "internal pole");
  // Eq. 1.6 is COUT's pole alone: with stages it is not the chain's output pole, and says so.
  out += d.stages.empty() ? fmt::format("f_out       {:.4g} Hz (output pole)\n", s.f_out_hz)
                          : fmt::format("f_out       {:.4g} Hz (closed form 1/(2 pi ROUT' COUT) from COUT alone; the "
                                        "stages shape the output: see poles and bandwidth)\n",
                                        s.f_out_hz);
  // Eq. 2.7a: a chain without DC gain is measured from its passband peak, and says so.
  const std::string ref =
      s.gain_reference.peak()
          ? fmt::format("referenced to the passband peak |H| = {:.6g} mV/(deg/s) at {:.4g} Hz",
                        s.gain_reference.gain_v_per_dps * 1e3, s.gain_reference.frequency_hz)
          : std::string();
  out += fmt::format("bandwidth   {:.4g} Hz (chain -3 dB{})\n", s.bandwidth_hz, ref.empty() ? "" : ", " + ref);
  std::string poles;
  for (double p : s.poles_hz) poles += (poles.empty() ? "" : ", ") + fmt::format("{:.4g}", p);
  out += fmt::format("poles       {} Hz\n", poles.empty() ? "none" : poles);
  out += swing_lines(s.range);
  out += rated_lines(s.rated, 12, false);  // Eq. 1.16; the swing is above
  out += self_test_lines(s.self_test, 12);  // Eq. 1.14
  if (s.noise_rms_dps)
    out += fmt::format("noise       {:.4g} deg/s rms ({:g} deg/s/rtHz over {:.4g} Hz noise bandwidth)\n",
                       *s.noise_rms_dps, d.part.noise_density_dps_per_rthz, *s.noise_bandwidth_hz) +
           (ref.empty() ? "" : "            (" + ref + ")\n");
  std::string why_not;
  const std::optional<AdcBudget> b = adc_budget_of(chain, s, why_not);
  if (b) out += adc_lines(*b);
  std::string why_no_budget;
  const std::optional<ErrorBudget> eb = b ? present::error_budget_of(chain, s, why_no_budget) : std::nullopt;
  if (eb) out += present::error_budget_text(*eb);  // Eqs. 10.3-10.8
  for (const auto& w : s.warnings) out += "warning: " + w + "\n";
  if (!why_not.empty()) out += "warning: " + why_not + "\n";
  if (!why_no_budget.empty()) out += "warning: " + why_no_budget + "\n";
  print(out);
}

}  // namespace

void setup_info(CLI::App& app) {
  auto opt = std::make_shared<InfoOptions>();
  CLI::App* sub = app.add_subcommand("info", "Summarise a design: components, sensitivity, null, poles, bandwidth, range, noise");
  sub->add_option("design", opt->design, "Design file (JSON)")->required();
  add_set_option(sub, opt->sets);
  sub->add_flag("--json", opt->json, "Print one JSON object");
  sub->callback([opt] { run_info(*opt); });
}

}  // namespace gyrochain::cli
