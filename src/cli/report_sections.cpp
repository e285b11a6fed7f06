// The design-review sections of the report's HTML (report_sections.hpp): tables only; every
// number comes from the library's BomLine, AdcBudget, RequirementsCheck, SelfTestShift and
// ToleranceResult.
#include "report_sections.hpp"

#include <array>

#include <fmt/core.h>

#include "gyrochain/units.hpp"
#include "present/json_out.hpp"

namespace gyrochain::cli {

namespace {

std::string th_row(std::initializer_list<const char*> heads) {
  std::string h = "<tr>";
  for (const char* x : heads) h += std::string("<th class=\"l\">") + x + "</th>";
  return h + "</tr>\n";
}

}  // namespace

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string bom_html(const std::vector<BomLine>& bom) {
  std::string h = "<h2 id=\"bom\">Bill of materials</h2>\n<table class=\"bom\">\n" +
                  th_row({"ref", "kind", "value", "tolerance", "series", "role"});
  for (const auto& b : bom)
    h += fmt::format("<tr><td class=\"l\">{}</td><td class=\"l\">{}</td><td>{}</td><td>{}</td><td class=\"l\">{}</td>"
                     "<td class=\"l\">{}</td></tr>\n",
                     html_escape(b.ref), html_escape(to_string(b.kind)), html_escape(b.value_text),
                     !b.tolerance_given ? std::string("not given")
                     : b.tolerance > 0.0 ? fmt::format("±{:g} %", b.tolerance * 100.0)
                                         : std::string("–"),
                     b.series ? html_escape(to_string(*b.series)) : std::string("–"),
                     html_escape(!b.dielectric ? b.role
                                               : fmt::format("{}; {}, {}", b.role, to_string(*b.dielectric), b.voltage_text)));
  return h + "</table>\n";
}

std::string adc_html(const AdcBudget& b) {
  std::string h = fmt::format("<h2 id=\"adc\">ADC</h2>\n<p>The ADC samples node <code>{}</code>: {} bits over {:g} to "
                              "{:g} V at {:g} Hz (docs/theory.md Eq. 8.3–8.9).</p>\n<table class=\"adc\">\n",
                              html_escape(b.output_node), b.adc.bits, b.adc.min_v, b.adc.max_v, b.adc.sample_rate_hz);
  const auto row = [&h](const char* k, const std::string& v) {
    h += std::string("<tr><th class=\"l\">") + k + "</th><td>" + v + "</td></tr>\n";
  };
  row("node", "<code>" + html_escape(b.output_node) + "</code>");
  row("LSB", fmt::format("{:.4g} mV = {:.4g} °/s", b.lsb_v * 1e3, b.lsb_dps));
  row("codes per °/s", fmt::format("{:.4g}", b.codes_per_dps));
  row("span used by the chain's range", fmt::format("{:.3g} %", b.span_used_percent));
  row("null", fmt::format("{:.1f} codes", b.null_codes));
  row(fmt::format("attenuation at fs/2 = {:g} Hz", b.nyquist_hz).c_str(), fmt::format("{:.2f} dB", b.attenuation_nyquist_db));
  row("noise in band (0 to fs/2)", fmt::format("{:.4g} °/s rms", b.noise_in_band_dps));
  row("noise above fs/2, folded into the band", fmt::format("{:.4g} °/s rms", b.noise_folded_dps));
  row("total noise at the ADC", fmt::format("{:.4g} °/s rms = {:.4g} mV rms = {:.3g} LSB rms", b.noise_total_dps,
                                            b.noise_total_v * 1e3, b.noise_rms_lsb));
  row("effective resolution", fmt::format("{:.2f} bits", b.effective_bits));
  return h + "</table>\n";
}

std::string error_budget_html(const ErrorBudget& b) {
  std::string h = fmt::format("<h2 id=\"error-budget\">Error budget</h2>\n<p>Every contributor at node <code>{}</code>, in "
                              "°/s and in LSB: tolerances at their half-width, drifts at the worse end of {:g} to {:g} °C, "
                              "noise at 3 sigma, quantization at ½ LSB; the scale factor at {:g} °/s, the usable range's larger side (docs/theory.md "
                              "Eqs. 10.3–10.8).</p>\n<table class=\"error-budget\">\n"
                              "<tr><th class=\"l\">contributor</th><th class=\"l\">effect</th><th>°/s</th><th>LSB</th>"
                              "<th class=\"l\">how</th></tr>\n",
                              html_escape(b.output_node), b.temp_min_c, b.temp_max_c, b.full_scale_dps);
  for (const ErrorContributor& c : b.contributors)
    if (c.dps)
      h += fmt::format("<tr><td class=\"l\">{}</td><td class=\"l\">{}</td><td>{:.4g}</td><td>{:.3g}</td><td class=\"l\">{}</td></tr>\n",
                       html_escape(c.name), html_escape(to_string(c.effect)), *c.dps, *c.lsb, html_escape(c.note));
    else  // not given: no value (not 0), the figure to add
      h += fmt::format("<tr class=\"not-given\"><td class=\"l\">{}</td><td class=\"l\">{}</td><td colspan=\"2\">not given</td>"
                       "<td class=\"l\">add {}</td></tr>\n",
                       html_escape(c.name), html_escape(to_string(c.effect)), html_escape(c.not_given));
  h += fmt::format("<tr><th class=\"l\">RSS</th><td></td><td>{:.4g}</td><td>{:.3g}</td><td></td></tr>\n", b.rss_dps, b.rss_lsb);
  h += fmt::format("<tr><th class=\"l\">worst case</th><td></td><td>{:.4g}</td><td>{:.3g}</td><td></td></tr>\n", b.worst_dps,
                   b.worst_lsb);
  h += "</table>\n";
  if (const std::string t = present::error_budget_excluded_text(b); !t.empty())
    h += "<p class=\"excluded\">" + html_escape(t) + ".</p>\n";
  return h;
}

std::string requirements_html(const Requirements& req, const RequirementsCheck& c) {
  std::string h = fmt::format("<h2 id=\"requirements\">Requirements</h2>\n<p>Checked against <code>{}</code> ({}) on the "
                              "whole netlist, with the requirements' ADC ({} bits, {:g} to {:g} V at {:g} Hz). "
                              "Overall: <b>{}</b>.</p>\n<table class=\"requirements\">\n",
                              html_escape(req.file), html_escape(req.part.model), req.adc.bits, req.adc.min_v,
                              req.adc.max_v, req.adc.sample_rate_hz, c.pass ? "pass" : "FAIL");
  h += "<tr><th class=\"l\">requirement</th><th>achieved</th><th>margin</th><th class=\"l\">result</th></tr>\n";
  for (const auto& r : c.rows)
    h += fmt::format("<tr class=\"{}\"><td class=\"l\">{}</td><td>{:.6g}</td><td>{:+.4g}</td><td class=\"l\">{}</td></tr>\n",
                     r.pass ? "pass" : "fail", html_escape(r.requirement), r.achieved, r.margin, r.pass ? "pass" : "FAIL");
  h += fmt::format("</table>\n<p>Yield {:.2f} % (95 % interval {:.2f} to {:.2f} %; target {:g} %), {} trials, seed {}.</p>\n",
                   c.yield_percent, c.yield_low_percent, c.yield_high_percent, req.yield_target_percent, c.yield_trials,
                   c.yield_seed);
  for (const auto& w : c.warnings) h += "<p class=\"warn\">Warning: " + html_escape(w) + "</p>\n";
  return h;
}

std::string self_test_html(const SelfTestShift& t) {
  std::string h = fmt::format(
      "<h2 id=\"self-test\">Self-test: production-test limits</h2>\n<p>Asserting ST1 or ST2 shifts node "
      "<code>{}</code> by the amounts below: the part's self-test figures over its nominal sensitivity S0 are the "
      "rate the self-test is worth, and times the chain's DC gain to that node they give its shift, so REXT "
      "(ROUT′/ROUT) and the stages are included (docs/theory.md Eq. 1.14). These are the limits a production test "
      "of this board should check the measured shift against. Columns as the datasheet prints them "
      "(– where it is blank); source: {}.</p>\n<table class=\"self-test\">\n",
      html_escape(t.node), html_escape(t.source));
  h += "<tr><th class=\"l\">pin</th><th>min (mV)</th><th>typ (mV)</th><th>max (mV)</th></tr>\n";
  const auto cell = [](const std::optional<double>& v) {
    return v ? fmt::format("<td>{:+.4g}</td>", *v * 1e3) : std::string("<td>–</td>");
  };
  for (const auto& [pin, s] : {std::pair<const char*, const Spread&>{"ST1", t.st1_v}, {"ST2", t.st2_v}})
    h += std::string("<tr><td class=\"l\">") + pin + "</td>" + cell(s.min) + cell(s.typ) + cell(s.max) + "</tr>\n";
  return h + "</table>\n";
}

namespace {

// The figures in the units the report prints them in: the null in mV (the sensitivity is in
// mV/(°/s) already, tolerance_figure_names).
struct FigureUnit {
  const char* label;
  double scale;
};
constexpr std::array<FigureUnit, tolerance_figure_count> figure_units{{{"sensitivity (mV/(°/s))", 1.0},
                                                                       {"null (mV)", 1e3},
                                                                       {"bandwidth (Hz)", 1.0},
                                                                       {"f_mid (Hz)", 1.0},
                                                                       {"range min (°/s)", 1.0},
                                                                       {"range max (°/s)", 1.0}}};

}  // namespace

std::string tolerance_html(const ToleranceResult& r) {
  std::string h = fmt::format(
      "<h2 id=\"tolerance\">Tolerance contributions</h2>\n<p>Each varied part alone at ±1 σ of its own law, "
      "every other at nominal (docs/theory.md Eq. 7.17): its signed contribution to each figure's standard "
      "deviation and, in brackets, its share of the linear variance. Below them the linear estimate √(Σσ²) and "
      "the standard deviation over the {} trials (seed {}, {}); where the two differ the figure is not linear "
      "in the parts over their tolerances.</p>\n<table class=\"contributions\">\n<tr><th class=\"l\">part</th>",
      r.trials, r.seed, html_escape(to_string(r.method)));
  for (const auto& u : figure_units) h += fmt::format("<th>{}</th>", html_escape(u.label));
  h += "</tr>\n";
  for (const auto& c : r.contributions) {
    h += "<tr><td class=\"l\">" + html_escape(c.parameter) + "</td>";
    for (std::size_t f = 0; f < tolerance_figure_count; ++f)
      // A contribution below 1e-9 of the figure's linear std is the solver's round-off (CMID on the
      // DC sensitivity gave +5.55e-13): shown as 0.
      h += std::abs(c.sigma[f]) <= 1e-9 * r.linear_std[f]
               ? std::string("<td>0 (0.0 %)</td>")
               : fmt::format("<td>{:+.3g} ({:.1f} %)</td>", c.sigma[f] * figure_units[f].scale, c.share_percent[f]);
    h += "</tr>\n";
  }
  h += "<tr class=\"total\"><td class=\"l\">linear std √(Σσ²)</td>";
  for (std::size_t f = 0; f < tolerance_figure_count; ++f)
    h += fmt::format("<td>{:.3g}</td>", r.linear_std[f] * figure_units[f].scale);
  h += "</tr>\n<tr class=\"total\"><td class=\"l\">trials std</td>";
  for (std::size_t f = 0; f < tolerance_figure_count; ++f)
    h += fmt::format("<td>{:.3g}</td>", r.figures[f].std * figure_units[f].scale);
  return h + "</tr>\n</table>\n";
}

std::string allan_points_html(const AllanResult& r, const std::string& unit) {
  std::string h = fmt::format(
      "<h2 id=\"allan-points\">Allan deviation per τ</h2>\n<p>The noise type identified at each τ (lag-1 "
      "autocorrelation, or the B1 ratio on few clusters: docs/theory.md Eq. 6.14, 6.15) sets that point's "
      "degrees of freedom and its {:g} % interval (Eq. 6.3a, 6.4). α is the exponent of S_y(f) ∝ f^α of the "
      "rate; the term is its IEEE 952 name (Q, N, B, K, R).</p>\n<table class=\"allan-points\">\n",
      r.ci_level * 100.0);
  h += "<tr><th>τ (s)</th><th>σ (" + html_escape(unit) +
       ")</th><th>interval</th><th>edf</th><th>clusters</th><th>α</th><th class=\"l\">noise type</th>"
       "<th class=\"l\">term</th><th class=\"l\">method</th><th class=\"l\">model's largest term</th>"
       "<th class=\"l\">note</th></tr>\n";
  for (const AllanPoint& p : r.points) {
    const bool id = p.noise_method != NoiseMethod::none;
    h += fmt::format("<tr><td>{:.4g}</td><td>{:.4g}</td><td>{:.4g} to {:.4g}</td><td>{:.4g}</td><td>{}</td><td>{}</td>"
                     "<td class=\"l\">{}</td><td class=\"l\">{}</td><td class=\"l\">{}</td><td class=\"l\">{}</td>"
                     "<td class=\"l\">{}</td></tr>\n",
                     p.tau_s, p.adev, p.ci_low, p.ci_high, p.edf, p.clusters, id ? fmt::format("{:+d}", p.alpha) : "–",
                     id ? html_escape(noise_type_name(p.alpha)) : "not identified", p.noise_term ? to_string(*p.noise_term) : "–",
                     id ? html_escape(to_string(p.noise_method)) : "–", p.model_term ? html_escape(noise_term_name(*p.model_term)) : "–",
                     html_escape(p.note));
  }
  return h + "</table>\n";
}

std::string contributions_csv(const ToleranceResult& r) {
  const auto& names = tolerance_figure_names();
  std::string t = "parameter";
  for (const char* n : names) t += std::string(",") + n + "_sigma";
  for (const char* n : names) t += std::string(",") + n + "_share_percent";
  t += "\n";
  for (const auto& c : r.contributions) {
    t += c.parameter;  // names are identifiers (S0, RSEN1, a stage element's name): no quoting needed
    for (double s : c.sigma) t += "," + format_shortest(s);
    for (double s : c.share_percent) t += "," + format_shortest(s);
    t += "\n";
  }
  return t;
}

std::string contributions_gp(const ToleranceResult& r, const std::string& csv_name) {
  std::string g = fmt::format(
      "set multiplot layout 2,3 title 'Share of the variance of each figure, each part alone at ±1 σ (Eq. 7.17)'\n"
      "set style fill solid 0.6\nset boxwidth 0.7\nunset key\nset yrange [0:100]\nset ylabel 'share (%)'\n"
      "set xtics rotate by 45 right noenhanced\nset xrange [-0.6:{}]\n",
      format_shortest(static_cast<double>(r.contributions.size()) - 0.4));
  for (std::size_t f = 0; f < tolerance_figure_count; ++f)
    // noenhanced: in gnuplot's enhanced text "f_mid" is f with a subscript m, then "id".
    g += fmt::format("set title '{}' noenhanced\nplot '{}' using 0:{}:xtic(1) with boxes lc rgb '#1f77b4'\n",
                     figure_units[f].label, csv_name, 2 + tolerance_figure_count + f);
  return g + "unset multiplot\n";
}

}  // namespace gyrochain::cli
