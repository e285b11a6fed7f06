// `gyrochain cout DESIGN --bandwidth HZ`: the COUT that gives the chain a target bandwidth.
#include <memory>

#include <fmt/core.h>

#include "commands.hpp"
#include "common.hpp"
#include "json_out.hpp"
#include "present/requests.hpp"
#include "gyrochain/designer.hpp"
#include "gyrochain/error.hpp"

namespace gyrochain::cli {

using namespace gyrochain::present;  // the presentation layer's builders (json_out.hpp)

namespace {

struct CoutOptions {
  std::string design;
  std::vector<std::string> sets;  // --set NAME=VALUE
  std::string bandwidth;
  std::string series = "E12";
  std::string write_design;  // --write-design FILE
  bool json = false;
};

// The request's fields by the flags that give them.
constexpr std::initializer_list<FlagName> cout_flags = {{"bandwidth_hz", "--bandwidth"}, {"series", "--series"}};

void run_cout(const CoutOptions& o) {
  const double target = with_flag_names(cout_flags, [&] { return present::cout_bandwidth_arg(o.bandwidth); });
  const ESeries series = with_flag_names(cout_flags, [&] { return present::series_arg(o.series); });
  if (!o.write_design.empty()) check_output_path(o.write_design);
  const Design d = load_design_arg(o.design, o.sets);
  const CoutDesign r = with_flag_names(cout_flags, [&] { return present::run_cout(d, target, series); });
  if (!o.write_design.empty()) write_design_file(o.write_design, apply_cout(d, r, series));
  if (o.json) {
    print_json(with_design_written(cout_json(d, series, r), o.write_design));
    return;
  }
  std::string out;
  out += fmt::format("design          {}\n", d.name);
  out += fmt::format("target          {:.6g} Hz (chain -3 dB at node {})\n", r.target_bandwidth_hz, d.output);
  out += fmt::format("COUT exact      {}\n", format_engineering(r.cout_exact_f, Unit::farad, 6));
  out += fmt::format("f_mid           {:.6g} Hz ({})\n", r.f_mid_hz, d.part.external_mid_capacitor() ? "CMID pole" : "internal pole");
  out += fmt::format("max bandwidth   {:.6g} Hz (COUT -> 0)\n", r.max_bandwidth_hz);
  out += fmt::format("{:<7} {:<6} {:>10} {:>14} {:>10} {:>16}\n", "series", "side", "cout", "bandwidth_hz",
                     "error_%", "noise_rms_dps");
  for (const auto& k : r.candidates)
    out += fmt::format("{:<7} {:<6} {:>10} {:>14.6g} {:>+10.3f} {:>16}\n", to_string(k.series), to_string(k.side),
                       format_engineering(k.cout_f, Unit::farad, 3), k.bandwidth_hz, k.error_percent,
                       k.noise_rms_dps ? fmt::format("{:.4g}", *k.noise_rms_dps) : std::string("-"));
  if (!o.write_design.empty()) out += "design written   " + o.write_design + "\n";
  for (const auto& w : r.warnings) out += "warning: " + w + "\n";
  print(out);
}

}  // namespace

void setup_cout(CLI::App& app) {
  auto opt = std::make_shared<CoutOptions>();
  CLI::App* sub = app.add_subcommand("cout", "COUT for a target chain bandwidth, with the nearest preferred parts");
  sub->add_option("design", opt->design, "Design file (JSON)")->required();
  add_set_option(sub, opt->sets);
  sub->add_option("--bandwidth", opt->bandwidth, "Target -3 dB bandwidth of the whole chain (Hz, suffixes allowed)")
      ->required()
      ->allow_extra_args(false);
  sub->add_option("--series", opt->series, "Preferred-value series: E6, E12, E24, E48, E96, E192")
      ->capture_default_str();
  sub->add_option("--write-design", opt->write_design,
                  "Save the design with the chosen COUT (the --series part whose bandwidth is nearest the target) to FILE");
  sub->add_flag("--json", opt->json, "Print one JSON object");
  sub->callback([opt] { run_cout(*opt); });
}

}  // namespace gyrochain::cli
