// `gyrochain export DESIGN --format F --out FILE`: a hand-off file of the design (the formats of
// include/gyrochain/export.hpp); this file only reads the options and writes the text.
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "common.hpp"
#include "gyrochain/calibration_file.hpp"
#include "gyrochain/chain.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/export.hpp"
#include "present/export_args.hpp"

namespace gyrochain::cli {

namespace {

struct ExportCliOptions {
  std::string design;
  std::vector<std::string> sets;    // --set NAME=VALUE (the design's changes or the format's figures)
  std::string format;
  std::string out;
  std::string calibration;
  std::string allan;
  std::string inflate;
  std::vector<std::string> params;  // --param NAME=VALUE: --set's older spelling
  std::string date;
  bool list = false;
};

std::string list_text() {
  std::size_t width = 0;
  for (const ExportFormat& f : export_formats()) width = std::max(width, f.name.size());
  std::string text;
  for (const ExportFormat& f : export_formats()) {
    text += fmt::format("{:<{}}  {}\n", f.name, width, f.summary);
    for (const ExportParameter& p : f.parameters)
      text += fmt::format("{:<{}}    --set {}=...: {}\n", "", width, p.name, p.summary);
  }
  return text;
}

void run_export(const ExportCliOptions& o) {
  if (o.list) {
    if (!o.design.empty() || !o.format.empty() || !o.out.empty())
      throw InputError("--list: lists the formats; give it alone, without a design, --format or --out");
    print(list_text());
    return;
  }
  if (o.design.empty()) throw InputError("design: a design file is required (or --list for the formats)");
  if (o.format.empty()) throw InputError("--format: required, one of the formats of --list");
  if (o.out.empty()) throw InputError("--out: required, the file to write (- for stdout)");
  with_flag_names(cli_flags::export_args, [&] { present::check_export_format(o.format); });
  // An output naming an input (design, --calibration, --allan; by device and inode) was refused
  // by collect_inputs before this ran.
  check_output_path(o.out);

  // --set NAME=VALUE: a change to the design, or a figure the format declares (--param alike).
  const Design plain = load_design_arg(o.design);
  std::vector<std::string> sets = o.sets;
  sets.insert(sets.end(), o.params.begin(), o.params.end());
  const present::ExportSets split =
      with_flag_names(cli_flags::export_args, [&] { return present::export_sets(plain, o.format, sets); });
  const Design d = split.design.empty() ? plain : load_design_arg(o.design, split.design);
  const Chain chain = make_chain(d);  // derived once: every format reads it
  const std::string text = with_flag_names(cli_flags::export_args, [&] {
    return present::export_run(chain, {.design_file = o.design, .format = o.format, .calibration = o.calibration,
                                   .allan_file = o.allan, .inflate = o.inflate, .params = split.params, .date = o.date,
                                   .allan_file_words = cli_flags::export_allan_words,
                                   .param_words = cli_flags::export_param_words});
  });
  write_output(o.out, text);
}

}  // namespace

void setup_export(CLI::App& app) {
  auto opt = std::make_shared<ExportCliOptions>();
  CLI::App* sub = app.add_subcommand("export", "Write a hand-off file of the design: BOM, schematic (SVG, KiCad), SPICE, firmware "
                                     "header, or its noise figures for a navigation tool (Kalibr, PX4, ...)");
  sub->add_option("design", opt->design, "Design file (JSON)");
  add_set_option(sub, opt->sets)
      ->description("NAME=VALUE, repeatable: a change to the design (cout=27n, adc.bits=16; designs/README.md) or a "
                    "figure the format needs that the design lacks (accelerometer_noise_density=0.002; --list)");
  sub->add_option("--format", opt->format, "Export format (see --list)");
  sub->add_option("--out", opt->out, "File to write (- for stdout)");
  sub->add_option("--calibration", opt->calibration,
                  "Calibration file (calibrate --out): the measured figures, for the formats that use them");
  sub->add_option("--allan", opt->allan, "Allan result file (allan --json), for the noise formats");
  sub->add_option("--inflate", opt->inflate, "Factor on the noise figures (> 0), recorded in the file; default 1");
  sub->add_option("--param", opt->params, "NAME=VALUE: the same as --set (its older spelling, kept for old scripts)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub->add_option("--date", opt->date, "Date stamped into the file, YYYY-MM-DD (default: today, UTC)");
  sub->add_flag("--list", opt->list, "List the formats, one line each, and the figures each takes by --set");
  sub->callback([opt] { run_export(*opt); });
}

}  // namespace gyrochain::cli
