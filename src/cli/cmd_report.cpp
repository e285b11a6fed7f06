// `gyrochain report DESIGN --out DIR`: writes the report's data (build_report, src/report.cpp) as
// report.html, report.json, CSVs and gnuplot scripts, with the SVGs gnuplot renders from them.
// GCC 12 reports -Warray-bounds inside nlohmann's set_parents (JSON_DIAGNOSTICS) on the object
// branch of a value it has just made a string, once these small writers inline it; off here.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Warray-bounds"
#endif
#include <algorithm>
#include <array>
#include <tuple>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <utility>
#include <unistd.h>

#include <fmt/core.h>

#include "commands.hpp"
#include "common.hpp"
#include "gyrochain/error.hpp"
#include "../numfmt.hpp"
#include "gyrochain/noise.hpp"
#include "gyrochain/report.hpp"
#include "json_out.hpp"
#include "report_sections.hpp"
#include "gyrochain/units.hpp"

namespace gyrochain::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The command line of `gyrochain report`.
struct CliReportOptions {
  std::string design;
  std::vector<std::string> sets;  // --set NAME=VALUE
  std::string data;
  std::string profile;
  std::string requirements;
  std::string allan_data;
  std::string allan_column = "output_v";
  std::string allan_time_column;
  bool allan_codes = false;
  std::string allan_fs;
  std::uint64_t seed = 1;
  long long trials = 20000;
  std::string fs;
  bool quiet = false;
  std::string out;
};

// Progress on stderr, only for a person watching a terminal.
class Progress {
 public:
  explicit Progress(bool quiet) : on_(!quiet && ::isatty(STDERR_FILENO) == 1) {}
  void step(const std::string& what) const {
    if (on_) std::fprintf(stderr, "report: %s\n", what.c_str());
  }

 private:
  bool on_;
};

// A figure: its CSV, its gnuplot script and (when gnuplot ran) its SVG.
struct Figure {
  std::string name;     // file stem
  std::string title;    // caption title
  std::string caption;  // what it shows
  bool rendered = false;  // gnuplot made name.svg
};

std::string num(double v) { return format_shortest(v); }

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw InputError(path.string() + ": cannot be written");
}

// CSV with a header row; every number in shortest round-trip form.
class Csv {
 public:
  explicit Csv(const std::string& header) : text_(header + "\n") {}
  Csv& row(std::initializer_list<double> values) {
    bool first = true;
    for (double v : values) {
      if (!first) text_ += ',';
      first = false;
      append_shortest(text_, v);
    }
    text_ += '\n';
    return *this;
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

std::string gp_header(const std::string& name, int width = 900, int height = 560) {
  return fmt::format(
      "# gnuplot script for {0}.svg; edit and rerun with: gnuplot {0}.gp\n"
      "set encoding utf8\n"
      "set terminal svg size {1},{2} dynamic font 'Helvetica,13' background '#ffffff'\n"
      "set output '{0}.svg'\n"
      "set datafile separator ','\n"
      "set datafile columnheaders\n"
      "set grid lc rgb '#dddddd'\n"
      "set key top right box opaque\n",
      name, width, height);
}

// Quote a string for a gnuplot single-quoted literal.
std::string gq(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out;
}

bool have_gnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

// Run gnuplot on name.gp inside dir; true when name.svg was made.
bool render(const fs::path& dir, const std::string& name) {
  const std::string cmd = "cd '" + dir.string() + "' && gnuplot '" + name + ".gp' >'" + name +
                          ".gnuplot.log' 2>&1";
  const bool ok = std::system(cmd.c_str()) == 0 && fs::exists(dir / (name + ".svg"));
  std::error_code ec;
  if (ok) fs::remove(dir / (name + ".gnuplot.log"), ec);
  return ok;
}

// The SVG file's markup without its XML prolog, for inlining in the HTML.
std::string inline_svg(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  const auto pos = s.find("<svg");
  return pos == std::string::npos ? std::string() : s.substr(pos);
}

std::string today() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
  return buf;
}

// The default experiment of a design: profiles/paper_table1.json beside it, else the shipped one
// (find_shipped_file), so a design written anywhere by `gyrochain design` has a report.
std::string default_profile(const Design& d) {
  const std::string p = find_shipped_file("profiles/paper_table1.json", d.file);
  if (p.empty())
    throw InputError("--profile: no default profile (profiles/paper_table1.json beside " + d.file +
                     " or in the installed designs folder); give --profile FILE or --data FILE");
  return p;
}

// What the writers below share: the directory they write into, the figures they add and the
// notes for the HTML and report.json.
struct Output {
  fs::path dir;
  std::vector<Figure> figures;
  std::vector<std::string> notes;
};

void write_response(Output& out, const Design& d, const Report& r) {
  const ChainSummary& s = r.summary;
  Csv c("frequency_hz,gain_mv_per_dps,magnitude_db,phase_deg,group_delay_s");
  for (const auto& p : r.response.sweep) c.row({p.frequency_hz, to_mv_per_dps(p.gain_v_per_dps), p.magnitude_db, p.phase_deg, p.group_delay_s});
  write_text(out.dir / "bode.csv", c.text());
  std::string gp = gp_header("bode", 900, 640);
  gp += "set logscale x\nset format x '10^{%L}'\nset multiplot layout 2,1\n";
  // Labels level, each on its own line (0.1 of the panel, more than a text line): f_out and the
  // -3 dB point are often close together, and rotated labels at one height overlapped. Each sits
  // left of its line, in ascending frequency from the bottom, on an opaque box.
  std::vector<std::pair<double, std::string>> marks{
      {s.f_mid_hz, "f_{mid}"}, {s.f_out_hz, "f_{out}"}, {s.bandwidth_hz, "f_{-3 dB}"}};
  std::sort(marks.begin(), marks.end());
  gp += "set style textbox opaque noborder\n";
  for (std::size_t i = 0; i < marks.size(); ++i) {
    const double f = marks[i].first;
    gp += fmt::format("set arrow from {0},graph 0 to {0},graph 1 nohead dt 2 lc rgb '#aa3333'\n", num(f));
    gp += fmt::format("set label '{} {:.4g} Hz' at {},graph {:.2f} right offset -0.5,0 boxed front tc rgb '#aa3333'\n",
                      gq(marks[i].second), f, num(f), 0.08 + 0.1 * static_cast<double>(i));
  }
  gp += "set ylabel 'gain (dB re 1 V/(°/s))'\nset title 'Magnitude'\n"
        "plot 'bode.csv' using 1:3 with lines lw 2 lc rgb '#1f77b4' title '|H|'\n"
        "unset label\nset xlabel 'frequency (Hz)'\nset ylabel 'phase (°)'\nset title 'Phase'\n"
        "plot 'bode.csv' using 1:4 with lines lw 2 lc rgb '#ff7f0e' title 'phase'\nunset multiplot\n";
  write_text(out.dir / "bode.gp", gp);
  out.figures.push_back({"bode", "Frequency response",
                         fmt::format("Gain and phase of the chain from rate to the {} node; dashed: the CMID pole "
                                     "f_mid = {:.4g} Hz, the output pole f_out = {:.4g} Hz and the chain's -3 dB "
                                     "point {:.4g} Hz.",
                                     d.output, s.f_mid_hz, s.f_out_hz, s.bandwidth_hz)});
}

json response_json(const Report& r) {
  json resp;
  resp["bandwidth_hz"] = r.summary.bandwidth_hz;
  resp["poles_hz"] = r.summary.poles_hz;
  resp["dc_gain_mv_per_dps"] = to_mv_per_dps(r.summary.sensitivity_v_per_dps);
  json at = json::array();
  for (const auto& p : r.response.spot)
    at.push_back({{"frequency_hz", p.frequency_hz}, {"gain_mv_per_dps", to_mv_per_dps(p.gain_v_per_dps)}, {"phase_deg", p.phase_deg},
                  {"group_delay_s", p.group_delay_s}});
  resp["points"] = at;
  return resp;
}

void write_step(Output& out, const Report& r) {
  const ReportStep& st = r.step;
  const double rate = st.metrics.rate_dps;
  Csv c("time_s,rate_dps,output_v");
  for (std::size_t k = 0; k < st.time_s.size(); ++k) c.row({st.time_s[k], st.rate_dps[k], st.output_v[k]});
  write_text(out.dir / "step.csv", c.text());
  const StepMetrics& m = st.metrics.simulated;
  // The axis in ms over the curve, which spans three settling times; the 2 % band and the instant
  // the output enters it for good.
  const double band = 0.02 * std::fabs(st.metrics.final_v - st.metrics.initial_v);
  std::string gp = gp_header("step");
  gp += fmt::format("set xlabel 'time (ms)'\nset ylabel 'output (V)'\nset title 'Step 0 → {:g} °/s'\n", rate);
  gp += fmt::format("set xrange [0:{}]\nset key bottom right box opaque\n", num(st.time_s.back() * 1e3));
  for (double y : {st.metrics.final_v - band, st.metrics.final_v + band})
    gp += fmt::format("set arrow from graph 0,first {0} to graph 1,first {0} nohead dt 2 lc rgb '#888888'\n", num(y));
  gp += fmt::format("set arrow from {0},graph 0 to {0},graph 1 nohead dt 3 lc rgb '#aa3333'\n"
                    "set label 'settled (2 %) at {1:.4g} ms' at {0},graph 0.5 offset 0.5,0 tc rgb '#aa3333'\n",
                    num(m.settling_time_s * 1e3), m.settling_time_s * 1e3);
  gp += "plot 'step.csv' using ($1*1000):3 with lines lw 2 lc rgb '#1f77b4' title 'output (simulated, exact FOH)'\n";
  write_text(out.dir / "step.gp", gp);
  out.figures.push_back({"step", "Step response",
                         fmt::format("Output for a rate step 0 → {:g} °/s at t = 0: rise time (10–90 %) {:.4g} ms, "
                                     "settling (2 %) {:.4g} ms, overshoot {:.3g} %, delay (50 %) {:.4g} ms; simulated, dashed: the ±2 % band.",
                                     rate, m.rise_time_s * 1e3, m.settling_time_s * 1e3, m.overshoot_percent,
                                     m.delay_s * 1e3)});
}

void write_calibration(Output& out, const Report& r) {
  const Calibration& cal = r.calibration;
  const ReportCalibrationSeries& se = r.calibration_series;
  Csv c5("output_from_null_v,rate_ref_dps,rate_fit_dps");
  Csv c6("reading,rate_ref_dps,group_error_percent,mean_error_percent,fit_error_percent");
  Csv cr("rate_ref_dps,residual_percent_fs");
  for (std::size_t i = 0; i < se.rate_ref_dps.size(); ++i) {
    c5.row({se.output_from_null_v[i], se.rate_ref_dps[i], se.rate_fit_dps[i]});
    c6.row({static_cast<double>(i + 1), se.rate_ref_dps[i], se.group_error_percent[i], se.mean_error_percent[i],
            se.fit_error_percent[i]});
    cr.row({se.rate_ref_dps[i], se.residual_percent_fs[i]});
  }
  write_text(out.dir / "fig5_rate_vs_voltage.csv", c5.text());
  write_text(out.dir / "fig6_errors.csv", c6.text());
  write_text(out.dir / "residuals.csv", cr.text());
  std::string g5 = gp_header("fig5_rate_vs_voltage");
  g5 += fmt::format(
      "set xlabel 'V, output from the null (V)'\nset ylabel 'ω, reference rate (°/s)'\n"
      "set key top left box opaque\n"
      "set title 'ω = {:.5g} V {:+.4g}   (R² = {:.5f}, n = {})'\n"
      "plot 'fig5_rate_vs_voltage.csv' using 1:2 with points pt 7 ps 0.6 lc rgb '#1f77b4' title '{} readings', \\\n"
      "     {}*x+({}) with lines lw 2 lc rgb '#d62728' title 'least squares (Eq. 4)'\n",
      cal.fit.slope, cal.fit.intercept, cal.fit.r2, cal.fit.n, r.data_simulated ? "simulated" : "measured",
      num(cal.fit.slope), num(cal.fit.intercept));
  write_text(out.dir / "fig5_rate_vs_voltage.gp", g5);
  out.figures.push_back({"fig5_rate_vs_voltage", "Rate against output (paper Fig. 5)",
                         fmt::format("Reference rate against the {} output, taken from the null ({:.6g} V, {}), "
                                     "with the least-squares line ω = {:.5g}·V {:+.4g} (paper Eq. 4); R² = {:.5f}.",
                                     r.data_simulated ? "simulated" : "measured", cal.null_v, cal.null_source, cal.fit.slope, cal.fit.intercept, cal.fit.r2)});
  std::string g6 = gp_header("fig6_errors");
  g6 += "set xlabel 'reading'\nset ylabel 'rate error (% of reference)'\nset key bottom right box opaque\n"
        "set title 'Rate error of each reading under the three relations'\n"
        "set arrow from graph 0,first 3 to graph 1,first 3 nohead dt 2 lw 1.5 lc rgb '#aa3333'\n"
        "set arrow from graph 0,first -3 to graph 1,first -3 nohead dt 2 lw 1.5 lc rgb '#aa3333'\n"
        "set yrange [-4:4]\n"
        "plot 'fig6_errors.csv' using 1:3 with linespoints pt 7 ps 0.5 title '(a) own-group k', \\\n"
        "     '' using 1:4 with linespoints pt 5 ps 0.5 title '(b) mean k (Eq. 3)', \\\n"
        "     '' using 1:5 with linespoints pt 9 ps 0.5 title '(c) fitted line (Eq. 4)'\n";
  write_text(out.dir / "fig6_errors.gp", g6);
  out.figures.push_back({"fig6_errors", "Error analysis (paper Fig. 6)",
                         fmt::format("Rate error of every {} reading in % of its reference rate, with the ±3 % band. "
                                     "Largest: {:.3g} % with each rate's own k (a), {:.3g} % with the mean k (b), "
                                     "{:.3g} % with the fitted line (c).",
                                     r.data_simulated ? "simulated" : "measured", cal.group_max_percent,
                                     cal.mean_max_percent, cal.fit_max_percent)});
  std::string gr = gp_header("residuals");
  gr += "set xlabel 'reference rate (°/s)'\nset ylabel 'residual (% of full scale)'\n"
        "set title 'Residuals of V = S·ω + V0'\n"
        "plot 'residuals.csv' using 1:2 with points pt 7 ps 0.6 lc rgb '#2ca02c' title 'residual', 0 with lines lc rgb '#888888' notitle\n";
  write_text(out.dir / "residuals.gp", gr);
  out.figures.push_back({"residuals", "Residuals",
                         fmt::format("Residuals of the inverse fit V = S·ω + V0 in % of full scale ({:.4g} °/s); "
                                     "nonlinearity {:.3g} %FS.",
                                     cal.full_scale_dps, cal.nonlinearity_percent_fs)});
}

void write_allan(Output& out, const ReportAllan& a) {
  const AllanResult& al = a.result;
  Csv c("tau_s,adev_dps,ci_low_dps,ci_high_dps");
  for (const auto& p : al.points) c.row({p.tau_s, p.adev, p.ci_low, p.ci_high});
  write_text(out.dir / "allan.csv", c.text());
  std::string g = gp_header("allan");
  g += "set logscale xy\nset format x '10^{%L}'\nset format y '10^{%L}'\n"
       "set xlabel 'τ (s)'\nset ylabel 'σ(τ) (°/s)'\nset title 'Overlapping Allan deviation'\n";
  g += fmt::format("plot 'allan.csv' using 1:2:3:4 with yerrorbars pt 7 ps 0.5 lc rgb '#1f77b4' title 'OADEV "
                   "({}) with interval'",
                   a.measured ? "measured" : "simulated");
  if (al.arw) g += fmt::format(", \\\n     {}/sqrt(x) dt 2 lw 1.5 lc rgb '#d62728' title 'N/√τ'", num(*al.arw));
  if (al.bias_instability)
    g += fmt::format(", \\\n     0.664*{} dt 3 lw 1.5 lc rgb '#2ca02c' title '0.664 B'", num(*al.bias_instability));
  if (al.rrw) g += fmt::format(", \\\n     {}*sqrt(x/3) dt 4 lw 1.5 lc rgb '#9467bd' title 'K√(τ/3)'", num(*al.rrw));
  g += "\n";
  write_text(out.dir / "allan.gp", g);
  // Per hour: 60 sqrt(s) per sqrt(h) (Eq. 6.9).
  std::string terms;
  if (al.arw && al.noise_density)
    terms += fmt::format("N = {:.4g} °/s/√s ({:.4g} °/√h; n = √2·N = {:.4g} °/s/√Hz, the one-sided density; "
                         "the often-quoted n·60 = {:.4g} °/√h)",
                         *al.arw, per_rt_s_to_per_rt_h(*al.arw), *al.noise_density, per_rt_s_to_per_rt_h(*al.noise_density));
  if (al.bias_instability) terms += fmt::format("{}B = {:.4g} °/s", terms.empty() ? "" : "; ", *al.bias_instability);
  if (al.rrw) terms += fmt::format("{}K = {:.4g} °/s/√s", terms.empty() ? "" : "; ", *al.rrw);
  const std::string record =
      a.measured ? fmt::format("the measured log {}, column {} ({:g} s at {:g} Hz, converted through the design)",
                               a.file, a.column, a.duration_s, a.sample_rate_hz)
                 : fmt::format("a simulated zero-rate record ({:g} s at {:g} Hz)", a.duration_s, a.sample_rate_hz);
  out.figures.push_back({"allan", a.measured ? "Allan deviation (measured)" : "Allan deviation (simulated)",
                         "Overlapping Allan deviation of " + record +
                             " with its confidence intervals and the asymptotes of the identified terms" +
                             (terms.empty() ? std::string(".") : ": " + terms + ".")});
}

void write_tolerance(Output& out, const Report& r) {
  const ToleranceResult& tr = r.tolerance;
  const auto& names = tolerance_figure_names();
  std::string text;
  for (std::size_t f = 0; f < tolerance_figure_count; ++f)
    text += std::string(f ? "," : "") + names[f] + "_bin," + names[f] + "_count";
  text += "\n";
  const std::size_t bins = r.tolerance_histograms[0].counts.size();
  for (std::size_t b = 0; b < bins; ++b) {
    for (std::size_t f = 0; f < tolerance_figure_count; ++f) {
      if (f) text += ',';
      append_shortest(text, r.tolerance_histograms[f].centre[b]);
      text += ',';
      text += std::to_string(r.tolerance_histograms[f].counts[b]);
    }
    text += '\n';
  }
  write_text(out.dir / "tolerance_histograms.csv", text);
  std::string g = gp_header("tolerance_histograms", 1000, 640);
  g += "set multiplot layout 2,3 title 'Monte Carlo: " + std::to_string(tr.trials) + " trials, seed " +
       std::to_string(tr.seed) + "'\nset style fill solid 0.6\nunset key\nset ylabel 'trials'\n";
  const char* labels[] = {"sensitivity (mV/(°/s))", "null (V)", "bandwidth (Hz)", "f_{mid} (Hz)",
                          "range min (°/s)", "range max (°/s)"};
  for (std::size_t f = 0; f < tolerance_figure_count; ++f)
    g += fmt::format("set xlabel '{}'\nset xtics rotate by 30 right\nplot 'tolerance_histograms.csv' using {}:{} with boxes lc rgb '#1f77b4'\n",
                     labels[f], 2 * f + 1, 2 * f + 2);
  g += "unset multiplot\n";
  write_text(out.dir / "tolerance_histograms.gp", g);
  const auto& sb = tr.figures[static_cast<std::size_t>(ToleranceFigure::bandwidth)];
  const auto& sn = tr.figures[static_cast<std::size_t>(ToleranceFigure::null)];
  out.figures.push_back({"tolerance_histograms", "Tolerance histograms",
                         fmt::format("Spread of the six figures over {} seeded trials (uniform within each tolerance, "
                                     "{}); bandwidth p01–p99 {:.4g}–{:.4g} Hz, null p01–p99 {:.4g}–{:.4g} V.",
                                     tr.trials, tr.method, sb.p01, sb.p99, sn.p01, sn.p99)});
}

// Eq. 7.17: each part's share of each figure's spread, as a bar chart beside the table.
void write_contributions(Output& out, const Report& r) {
  const ToleranceResult& tr = r.tolerance;
  if (tr.contributions.empty()) return;
  write_text(out.dir / "tolerance_contributions.csv", contributions_csv(tr));
  write_text(out.dir / "tolerance_contributions.gp", gp_header("tolerance_contributions", 1000, 640) +
                                                          contributions_gp(tr, "tolerance_contributions.csv"));
  const auto largest = [&tr](ToleranceFigure f) {
    const auto i = static_cast<std::size_t>(f);
    const auto it = std::max_element(tr.contributions.begin(), tr.contributions.end(),
                                     [i](const auto& a, const auto& b) { return a.share_percent[i] < b.share_percent[i]; });
    return fmt::format("{} {:.3g} %", it->parameter, it->share_percent[i]);
  };
  out.figures.push_back({"tolerance_contributions", "Tolerance contributions",
                         fmt::format("Share of each figure's variance from each part alone at ±1 σ (Eq. 7.17; the "
                                     "table above). Largest: the bandwidth's {}, the null's {}.",
                                     largest(ToleranceFigure::bandwidth), largest(ToleranceFigure::null))});
}

// Render each figure with gnuplot when it is installed; the figures' HTML.
std::string render_figures(Output& out, const Progress& progress) {
  const bool gnuplot = have_gnuplot();
  progress.step(gnuplot ? "rendering figures with gnuplot" : "gnuplot not found: writing data and scripts only");
  std::string body;
  for (auto& f : out.figures) {
    f.rendered = gnuplot && render(out.dir, f.name);
    body += "<figure class=\"fig\" id=\"" + f.name + "\">\n";
    if (f.rendered)
      body += inline_svg(out.dir / (f.name + ".svg"));
    else
      body += "<div class=\"missing\">figure not rendered: " +
              std::string(gnuplot ? "gnuplot failed (see " + f.name + ".gnuplot.log)" : "gnuplot is not installed") +
              "; data in " + f.name + ".csv, script in " + f.name + ".gp</div>";
    body += "\n<figcaption><b>" + html_escape(f.title) + ".</b> " + html_escape(f.caption) + " Data: <code>" +
            f.name + ".csv</code>, script: <code>" + f.name + ".gp</code>.</figcaption>\n</figure>\n";
  }
  if (!gnuplot) out.notes.push_back("gnuplot is not installed: the figures were not rendered (apt-get install gnuplot-nox, then run each .gp script in this directory).");
  return body;
}

json report_json(const Design& d, const Report& r, const Output& out) {
  json figs = json::array();
  for (const auto& f : out.figures)
    figs.push_back({{"name", f.name}, {"csv", f.name + ".csv"},
                    {"script", f.name + ".gp"}, {"svg", f.rendered ? json(f.name + ".svg") : json(nullptr)}});
  json report;
  report["info"] = info_json(d, r.summary);
  report["response"] = response_json(r);
  report["step"] = step_json(d, r.step.metrics);
  report["bill_of_materials"] = present::bom_json(r.bom);
  report["adc"] = r.adc ? adc_json(*r.adc) : json(nullptr);
  report["requirements"] =
      r.requirements_check ? present::requirements_json(*r.requirements, *r.requirements_check) : json(nullptr);
  report["data_source"] = r.data_source;
  report["data_simulated"] = r.data_simulated;
  report["calibration"] = calibration_json(r.calibration);
  if (r.allan) {
    const ReportAllan& a = *r.allan;
    report["allan"] = allan_json(a.result, a.measured ? a.column : "rate_dps");
    report["allan"]["record"] = a.record;
    report["allan"]["measured"] = a.measured;
    report["allan"]["file"] = a.measured ? json(a.file) : json(nullptr);
    report["allan"]["fs_source"] = a.measured ? json(a.fs_source) : json(nullptr);
  } else {
    report["allan"] = nullptr;
  }
  report["tolerance"] = tolerance_json(d, r.tolerance_options, r.tolerance);
  report["figures"] = std::move(figs);
  report["notes"] = out.notes;
  report["generated"] = today();
  return report;
}

std::string report_html(const Design& d, const Report& r, const std::string& figures, const std::vector<std::string>& notes) {
  const ChainSummary& s = r.summary;
  const Calibration& cal = r.calibration;
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>gyrochain report: " +
       html_escape(d.name) + "</title>\n<style>\n"
       "body{font-family:Helvetica,Arial,sans-serif;max-width:1000px;margin:2em auto;color:#222;line-height:1.45}\n"
       "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}\n"
       "th{background:#f2f2f2}td.l,th.l{text-align:left}.banner{background:#fff3cd;border:1px solid #e0c060;padding:.6em 1em}\n"
       ".fig{margin:1.5em 0}.fig svg{max-width:100%;height:auto}figcaption{font-size:.92em;color:#444}\n"
       ".missing{border:1px dashed #aaa;padding:2em;color:#a00}.warn{color:#8a4b00}\n"
       "</style>\n</head>\n<body>\n";
  h += "<h1>gyrochain report: " + html_escape(d.name) + "</h1>\n<p>" + html_escape(d.part.model) + ", design file <code>" +
       html_escape(d.file) + "</code>. " + html_escape(d.description) + "</p>\n<p>Generated " + today() + ".</p>\n";
  if (r.data_simulated)
    h += "<p class=\"banner\"><b>The calibration data in this report are simulated</b> from the design (" +
         html_escape(r.data_source) + "), not taken on a rate table. Pass <code>--data readings.csv</code> to use "
         "readings of your own.</p>\n";
  else
    h += "<p>Calibration data: " + html_escape(r.data_source) + ".</p>\n";
  if (r.allan)
    h += "<p>Allan deviation: " + html_escape(r.allan->record) + ".</p>\n";
  h += "<h2>The chain</h2>\n<table>\n";
  auto row = [&h](const std::string& k, const std::string& v) {
    h += "<tr><th class=\"l\">" + html_escape(k) + "</th><td>" + html_escape(v) + "</td></tr>\n";
  };
  row("sensitivity", fmt::format("{:.6g} mV/(°/s)", s.sensitivity_v_per_dps * 1e3));
  row("null", fmt::format("{:.6g} V", s.null_v));
  row("ROUT′ = ROUT ∥ REXT", format_engineering(s.rout_eff_ohm, Unit::ohm, 6));
  row("CMID pole f_mid", fmt::format("{:.4g} Hz", s.f_mid_hz));
  row("output pole f_out", fmt::format("{:.4g} Hz", s.f_out_hz));
  row("chain −3 dB bandwidth", fmt::format("{:.4g} Hz", s.bandwidth_hz));
  row("range", fmt::format("{:.4g} to {:+.4g} °/s", s.range_min_dps, s.range_max_dps));
  if (s.noise_rms_dps)
    row("rate noise", fmt::format("{:.4g} °/s rms ({:g} °/s/√Hz over {:.4g} Hz noise bandwidth)", *s.noise_rms_dps,
                                  d.part.noise_density_dps_per_rthz, *s.noise_bandwidth_hz));
  h += "</table>\n";
  for (const auto& w : s.warnings) h += "<p class=\"warn\">Warning: " + html_escape(w) + "</p>\n";
  if (s.self_test) h += self_test_html(*s.self_test);
  h += bom_html(r.bom);
  if (r.adc) h += adc_html(*r.adc);
  if (r.requirements_check) h += requirements_html(*r.requirements, *r.requirements_check);
  h += std::string("<h2>Calibration (") + (r.data_simulated ? "simulated" : "measured") +
       " data)</h2>\n<p>Voltages are taken from the null, " + fmt::format("{:.6g} V", cal.null_v) +
       " (" + html_escape(cal.null_source) + "). Per-rate mean sensitivity (paper Table 1):</p>\n<table>\n"
       "<tr><th>rate (°/s)</th><th>readings</th><th>mean V (V)</th><th>k (mV/(°/s))</th><th>ω = (1000/k)·V</th></tr>\n";
  for (const auto& g : cal.groups)
    h += fmt::format("<tr><td>{:.6g}</td><td>{}</td><td>{:.6g}</td><td>{}</td><td>{}</td></tr>\n", g.rate_dps, g.count,
                     g.mean_v, g.sensitivity_mv_per_dps ? fmt::format("{:.4f}", *g.sensitivity_mv_per_dps) : "–",
                     g.slope_dps_per_v ? fmt::format("ω = {:.3f} V", *g.slope_dps_per_v) : "–");
  h += "</table>\n<table>\n";
  row("mean sensitivity k̄", fmt::format("{:.4f} mV/(°/s)", cal.mean_sensitivity_mv_per_dps));
  row("paper Eq. 3", fmt::format("ω = {:.3f} V", cal.mean_slope_dps_per_v));
  row("paper Eq. 4 (least squares)", fmt::format("ω = {:.3f} V {:+.4f}", cal.fit.slope, cal.fit.intercept));
  if (cal.fit.slope_ci95)
    row("slope 95 % interval", fmt::format("[{:.3f}, {:.3f}] (°/s)/V", (*cal.fit.slope_ci95)[0], (*cal.fit.slope_ci95)[1]));
  row("R, R² (paper Eq. 5)", fmt::format("{:.6f}, {:.6f}", cal.fit.r, cal.fit.r2));
  row("inverse fit V = S·ω + V0", fmt::format("S = {:.6g} mV/(°/s), V0 = {:.4g} mV", cal.inverse_fit.slope * 1e3,
                                              cal.inverse_fit.intercept * 1e3));
  row("largest error (a) own-group k", fmt::format("{:.3f} %", cal.group_max_percent));
  row("largest error (b) mean k", fmt::format("{:.3f} %", cal.mean_max_percent));
  row("largest error (c) fitted line", fmt::format("{:.3f} %", cal.fit_max_percent));
  row("nonlinearity", fmt::format("{:.3g} %FS", cal.nonlinearity_percent_fs));
  row("asymmetry", cal.asymmetry_percent ? fmt::format("{:.3g} %", *cal.asymmetry_percent)
                                         : std::string("not defined (one sign of rate only)"));
  h += "</table>\n";
  if (!cal.rejected.empty()) h += fmt::format("<p>{} readings rejected as clipped.</p>\n", cal.rejected.size());
  if (!r.tolerance.contributions.empty()) h += tolerance_html(r.tolerance);
  h += "<h2>Figures</h2>\n" + figures;
  h += "<h2>Notes</h2>\n<ul>\n<li>Noise convention: the noise density n (°/s/√Hz) is the one-sided amplitude spectral "
       "density; rms noise in a band is n·√ENBW, white-noise Allan deviation σ(τ) = n/√(2τ), so the IEEE angle random "
       "walk is N = n/√2 (σ(τ) = N/√τ). The often-quoted \"n·60 °/√h\" is given beside it where it appears.</li>\n"
       "<li>The paper calls the ROUT/COUT stage a \"band-pass\"; it is a first-order low-pass that passes DC. Its C_MD "
       "is the data sheet's CMID.</li>\n";
  for (const auto& n : notes) h += "<li>" + html_escape(n) + "</li>\n";
  h += "<li>Every number above is in <code>report.json</code>; each figure's data and gnuplot script sit beside "
       "this file.</li>\n</ul>\n";
  // Lets a browser test confirm every figure rendered with a nonzero size.
  h += "<script>\nwindow.addEventListener('load',function(){var f=document.querySelectorAll('figure.fig');var ok=0;"
       "f.forEach(function(x){var s=x.querySelector('svg');if(s){var r=s.getBoundingClientRect();if(r.width>0&&r.height>0)ok++;}});"
       "document.body.setAttribute('data-figures',f.length);document.body.setAttribute('data-figures-rendered',ok);});\n"
       "</script>\n</body>\n</html>\n";
  return h;
}

// A sibling directory the report is built in and renamed from at the end, so that a failure
// leaves no partial report; removed unless moved into place.
class PartialDir {
 public:
  explicit PartialDir(const fs::path& target)
      : path_(target.parent_path() / ("." + target.filename().string() + ".partial-" + std::to_string(::getpid()))) {}
  PartialDir(const PartialDir&) = delete;
  PartialDir& operator=(const PartialDir&) = delete;
  ~PartialDir() {
    std::error_code e;
    if (armed_) fs::remove_all(path_, e);
  }
  const fs::path& path() const { return path_; }
  void create() {
    std::error_code ec;
    fs::remove_all(path_, ec);
    fs::create_directories(path_);
    armed_ = true;
  }
  // Replace any earlier report at target in one step.
  void move_to(const fs::path& target) {
    std::error_code ec;
    if (fs::exists(target, ec)) {
      const fs::path old = target.parent_path() / ("." + target.filename().string() + ".old-" + std::to_string(::getpid()));
      fs::rename(target, old);
      fs::rename(path_, target);
      fs::remove_all(old, ec);
    } else {
      fs::rename(path_, target);
    }
    armed_ = false;
  }

 private:
  fs::path path_;
  bool armed_ = false;
};

void check_target(const std::string& out) {
  const fs::path target(out);
  std::error_code ec;
  if (fs::exists(target, ec) && !fs::is_directory(target, ec)) throw InputError(out + ": exists and is not a directory");
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(parent, ec)) throw InputError(out + ": directory " + parent.string() + " does not exist");
}

void run_report(const CliReportOptions& o) {
  if (o.out.empty()) throw InputError("--out: required (the report directory)");
  const std::initializer_list<FlagName> flags{{"trials", "--trials"},
                                              {"profile", "--profile"},
                                              {"sample_rate_hz", "--fs"},
                                              {"allan_sample_rate_hz", "--allan-fs"},
                                              {"allan_codes", "--allan-codes"}};
  ReportOptions ro;
  ro.seed = o.seed;
  ro.trials = o.trials;
  if (!o.fs.empty()) {
    ro.sample_rate_hz = option_value("--fs", o.fs, Unit::hertz);
    if (!(ro.sample_rate_hz > 0.0)) throw InputError("--fs: must be > 0 Hz, got \"" + o.fs + "\"");
  }
  if (!o.allan_fs.empty()) {
    ro.allan_sample_rate_hz = option_value("--allan-fs", o.allan_fs, Unit::hertz);
    if (!(ro.allan_sample_rate_hz > 0.0)) throw InputError("--allan-fs: must be > 0 Hz, got \"" + o.allan_fs + "\"");
  }
  ro.allan_data_path = o.allan_data;
  ro.allan_column = o.allan_column;
  ro.allan_time_column = o.allan_time_column;
  ro.allan_codes = o.allan_codes;
  with_flag_names(flags, [&] { check_report_options(ro); });
  const Progress progress(o.quiet);
  ro.progress = [&progress](const std::string& what) { progress.step(what); };
  const Design d = load_design_arg(o.design, o.sets);
  check_target(o.out);
  const fs::path target(o.out);
  ro.data_path = o.data;
  ro.requirements_path = o.requirements;
  if (o.data.empty()) ro.profile_path = o.profile.empty() ? default_profile(d) : o.profile;
  PartialDir tmp(target);
  ro.readings_origin = (tmp.path() / "readings.csv").string();
  const Report r = with_flag_names(flags, [&] { return build_report(d, ro); });

  tmp.create();
  Output out{tmp.path(), {}, r.warnings};
  write_response(out, d, r);
  write_step(out, r);
  if (r.data_simulated) write_text(out.dir / "readings.csv", readings_csv(r.simulated_readings));
  write_calibration(out, r);
  if (r.allan) write_allan(out, *r.allan);
  write_tolerance(out, r);
  write_contributions(out, r);
  const std::string figures_html = render_figures(out, progress);
  write_text(out.dir / "report.json", report_json(d, r, out).dump(2) + "\n");
  write_text(out.dir / "report.html", report_html(d, r, figures_html, out.notes));
  tmp.move_to(target);
  print(fmt::format("report: {}\n", (target / "report.html").string()));
}

}  // namespace

void setup_report(CLI::App& app) {
  auto opt = std::make_shared<CliReportOptions>();
  CLI::App* sub = app.add_subcommand("report", "Write a report (HTML, JSON, CSV, gnuplot figures) for a design");
  sub->add_option("design", opt->design, "Design file (JSON)")->required();
  add_set_option(sub, opt->sets);
  sub->add_option("--data", opt->data, "Measured readings CSV (default: simulate the design's experiment)");
  sub->add_option("--requirements", opt->requirements,
                  "Requirements file (JSON): adds the requirements table with pass/fail and the yield");
  CLI::Option* allan_opt = sub->add_option(
      "--allan-data", opt->allan_data,
      "Measured zero-rate log (CSV) for the Allan section, converted through the design as `allan --design` does "
      "(default: a simulated record)");
  sub->add_option("--allan-column", opt->allan_column, "Column of --allan-data (volts at the output node, or codes)")
      ->capture_default_str()
      ->needs(allan_opt);
  sub->add_option("--allan-time-column", opt->allan_time_column,
                  "Time column (s) of --allan-data that gives or checks its rate (default: time_s if present)")
      ->needs(allan_opt);
  sub->add_flag("--allan-codes", opt->allan_codes, "The --allan-data column holds codes of the design's ADC")
      ->needs(allan_opt);
  sub->add_option("--allan-fs", opt->allan_fs,
                  "Sample rate of --allan-data (Hz; default: from its time column, checked against it)")
      ->needs(allan_opt);
  sub->add_option("--profile", opt->profile, "Rate-table profile to simulate (default: profiles/paper_table1.json)");
  sub->add_option("--seed", opt->seed, "Seed of the simulations and the Monte Carlo")->capture_default_str();
  sub->add_option("--trials", opt->trials, "Monte Carlo trials")->capture_default_str();
  sub->add_option("--fs", opt->fs,
                  "Sample rate of the simulations (Hz; default 1000 for the schedule and 100 for the zero-rate "
                  "record, or the smallest whole multiple of the ADC's rate at least that)");
  sub->add_flag("--quiet", opt->quiet, "No progress on stderr");
  sub->add_option("--out", opt->out, "Report directory (replaced if it exists)")->required();
  sub->callback([opt] { run_report(*opt); });
}

}  // namespace gyrochain::cli
