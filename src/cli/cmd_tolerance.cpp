// `gyrochain tolerance DESIGN`: seeded Monte Carlo over the tolerances, corners and yield.
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

#include <fmt/core.h>

#include "commands.hpp"
#include "common.hpp"
#include "progress.hpp"
#include "json_out.hpp"
#include "present/requests.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/chain.hpp"
#include "gyrochain/tolerance.hpp"

namespace gyrochain::cli {

using namespace gyrochain::present;  // the presentation layer's builders (json_out.hpp)

namespace {

struct ToleranceCliOptions {
  std::string design;
  std::vector<std::string> sets;  // --set NAME=VALUE
  std::string trials = "10000";
  std::string seed = "1";
  unsigned threads = 0;
  std::vector<std::string> specs;
  bool netlist = false;
  bool json = false;
  std::string dist;
  std::string k;
  bool trim_null = false;
  std::string trim_series = "E96";
};

// --dist uniform|normal and --k K: one law for every varied quantity (Eq. 7.16).
std::optional<Distribution> parse_distribution(const std::string& dist, const std::string& k) {
  if (dist.empty()) {
    if (!k.empty()) throw InputError("--k: needs --dist normal (k is the tolerance in standard deviations)");
    return std::nullopt;
  }
  Distribution d;
  if (dist == "normal") d.kind = DistributionKind::normal;
  else if (dist != "uniform") throw InputError("--dist: must be \"uniform\" or \"normal\", got \"" + dist + "\"");
  if (!k.empty()) {
    if (d.kind != DistributionKind::normal) throw InputError("--k: only --dist normal takes k");
    d.k_sigma = option_value("--k", k, Unit::none);
    if (!(d.k_sigma > 0.0 && d.k_sigma <= 100.0)) throw InputError("--k: must be in (0, 100], got " + k);
  }
  return d;
}

std::string varied_text(const std::vector<ToleranceParameter>& ps) {
  bool all_uniform = true;
  for (const auto& p : ps) all_uniform = all_uniform && p.distribution.kind == DistributionKind::uniform;
  std::string varied;
  for (const auto& p : ps) {
    varied += (varied.empty() ? "" : ", ") +
              (p.absolute ? fmt::format("{} +/-{:g} V", p.name, p.half_width)
                          : fmt::format("{} +/-{:g} %", p.name, p.half_width * 100.0));
    if (!all_uniform)
      varied += p.distribution.kind == DistributionKind::uniform
                    ? std::string(" (uniform)")
                    : fmt::format(" (normal, k = {:g}: sigma = tolerance/{:g})", p.distribution.k_sigma,
                                  p.distribution.k_sigma);
  }
  if (varied.empty()) return "nothing";
  return all_uniform ? varied + " (uniform)" : varied;
}

// Eq. 7.17: each quantity's share of each figure's variance, and the linear std beside the trials'.
std::string contributions_text(const ToleranceResult& r) {
  if (r.contributions.empty()) return "";
  const std::array<const char*, tolerance_figure_count> head = {"sensitivity", "null", "bandwidth", "f_mid",
                                                                "range_min", "range_max"};
  std::string out = "contribution to each figure's variance, % (each part alone at +/-1 sigma, Eq. 7.17)\n";
  out += fmt::format("{:<22}", "part");
  for (const char* h : head) out += fmt::format(" {:>11}", h);
  out += "\n";
  for (const auto& c : r.contributions) {
    out += fmt::format("{:<22}", c.parameter);
    for (double s : c.share_percent) out += fmt::format(" {:>11.1f}", s);
    out += "\n";
  }
  out += fmt::format("{:<22}", "linear std");
  for (double s : r.linear_std) out += fmt::format(" {:>11.3g}", s);
  out += "\n";
  out += fmt::format("{:<22}", "trials std");
  for (const auto& f : r.figures) out += fmt::format(" {:>11.3g}", f.std);
  out += "\n";
  return out;
}

// The request's fields by the flags that give them.
constexpr std::initializer_list<FlagName> tolerance_flags = {{"trials", "--trials"}, {"seed", "--seed"}, {"spec", "--spec"}};

void run_tolerance_cli(const ToleranceCliOptions& o) {
  ToleranceOptions t;
  t.trials = with_flag_names(tolerance_flags, [&] { return present::tolerance_trials_arg(o.trials); });
  t.seed = with_flag_names(tolerance_flags, [&] { return present::seed_arg(o.seed); });
  if (o.threads > 256) throw InputError("--threads: must be <= 256, got " + std::to_string(o.threads));
  t.threads = o.threads;
  t.force_netlist = o.netlist;
  for (const auto& s : o.specs) t.specs.push_back(with_flag_names(tolerance_flags, [&] { return present::tolerance_spec_arg(s); }));
  t.distribution = parse_distribution(o.dist, o.k);
  t.trim_null = o.trim_null;
  if (o.trim_series == "exact") t.trim_series.reset();
  else {
    try {
      t.trim_series = parse_eseries(o.trim_series);
    } catch (const InputError& e) {
      throw InputError(std::string("--trim-series: ") + e.what() + " or exact");
    }
  }
  const Design d = load_design_arg(o.design, o.sets);
  const auto start = std::chrono::steady_clock::now();
  ToleranceResult r;
  {
    TerminalProgress progress("tolerance", "trials");
    t.progress = [&progress](long long done, long long total) { progress.update(done, total); };
    r = with_flag_names({{"trials", "--trials"}, {"k_sigma", "--k"}}, [&] { return run_tolerance(make_chain(d), t); });
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto& names = tolerance_figure_names();
  if (o.json) {
    nlohmann::json j = tolerance_json(d, t, r);
    j["elapsed_s"] = seconds;
    print_json(j);
    return;
  }
  std::string out;
  out += fmt::format("design     {}\n", d.name);
  // No elapsed time here: the text output is the same on every run (it is in --json's elapsed_s).
  out += fmt::format("trials     {} (seed {}, {} thread{}, {} path)\n", r.trials, r.seed, r.threads, r.threads == 1 ? "" : "s", to_string(r.method));
  out += fmt::format("varied     {}\n", varied_text(r.parameters));
  out += fmt::format("corners    {} evaluations ({})\n", r.corners, to_string(r.corner_method));
  out += fmt::format("{:<22} {:>11} {:>11} {:>10} {:>11} {:>11} {:>11} {:>11} {:>11}\n", "figure", "nominal", "mean",
                     "std", "p01", "p50", "p99", "worst_low", "worst_high");
  for (std::size_t f = 0; f < tolerance_figure_count; ++f) {
    const FigureStatistics& s = r.figures[f];
    out += fmt::format("{:<22} {:>11.5g} {:>11.5g} {:>10.3g} {:>11.5g} {:>11.5g} {:>11.5g} {:>11.5g} {:>11.5g}\n", names[f],
                       s.nominal, s.mean, s.std, s.p01, s.p50, s.p99, s.worst_low, s.worst_high);
  }
  out += fmt::format("range      range_min_dps, range_max_dps: the usable range at node {}, each board's swing "
                     "(Eq. 8.2) within its rated range x ROUT/ROUT' (Eq. 1.16)\n",
                     d.output);
  if (r.trim_target_null_v)
    out += fmt::format("trim       RNULL fitted per board after its null is measured at RATEOUT, to {:.4g} V "
                       "({} part, Eq. 7.18): the null_v spread is the trim's residual\n",
                       *r.trim_target_null_v, trim_series_name(r.trim_series));
  out += contributions_text(r);
  for (std::size_t i = 0; i < t.specs.size(); ++i)
    out += fmt::format("spec       {} in [{:g}, {:g}]: {:.4g} % pass\n", names[t.specs[i].figure], t.specs[i].lo,
                       t.specs[i].hi, r.spec_yield_percent[i]);
  if (r.yield_percent) out += fmt::format("yield      {:.4g} % (all specs)\n", *r.yield_percent);
  for (const auto& w : r.warnings) out += "warning: " + w + "\n";
  print(out);
}

}  // namespace

void setup_tolerance(CLI::App& app) {
  auto opt = std::make_shared<ToleranceCliOptions>();
  CLI::App* sub = app.add_subcommand("tolerance", "Seeded Monte Carlo over the component tolerances, worst-case corners and yield");
  sub->add_option("design", opt->design, "Design file (JSON)")->required();
  add_set_option(sub, opt->sets);
  sub->add_option("--trials", opt->trials, "Monte Carlo trials, 1 to 1e7")->capture_default_str();
  sub->add_option("--seed", opt->seed, "Random seed (the same seed gives the same numbers on any thread count)")
      ->capture_default_str();
  sub->add_option("--threads", opt->threads, "Worker threads (0 = all cores)")->capture_default_str();
  sub->add_option("--spec", opt->specs,
                  "Acceptance window NAME=LO:HI on a figure (sensitivity_mv_per_dps, null_v, bandwidth_hz, f_mid_hz, "
                  "range_min_dps, range_max_dps); LO or HI may be empty; repeatable")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub->add_option("--dist", opt->dist,
                  "Law of every tolerance: uniform (within +/- the tolerance) or normal (tolerance = k sigma); "
                  "default: the design's \"distributions\", else uniform");
  sub->add_option("--k", opt->k, "With --dist normal: the tolerance in standard deviations (default 3)");
  sub->add_flag("--trim-null", opt->trim_null,
                "Trimmed per board: each board's RNULL chosen after its null is measured (rnull's formula), so the "
                "null spread is the trim's residual");
  sub->add_option("--trim-series", opt->trim_series, "With --trim-null: series of the fitted RNULL (E6 ... E192, or exact)")
      ->capture_default_str();
  sub->add_flag("--netlist", opt->netlist, "Use the netlist solver even where the closed form applies");
  sub->add_flag("--json", opt->json, "Print one JSON object");
  sub->callback([opt] { run_tolerance_cli(*opt); });
}

}  // namespace gyrochain::cli
