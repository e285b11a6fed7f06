// `gyrochain export DESIGN --format F --out FILE`: a hand-off file of the design (the formats of
// include/gyrochain/export.hpp); this file only reads the options and writes the text.
#include <ctime>
#include <filesystem>
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "common.hpp"
#include "gyrochain/calibration_file.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/export.hpp"

namespace gyrochain::cli {

namespace {

struct ExportCliOptions {
  std::string design;
  std::vector<std::string> sets;    // --set NAME=VALUE (the design)
  std::string format;
  std::string out;
  std::string calibration;
  std::string allan;
  std::string inflate;
  std::vector<std::string> params;  // --param NAME=VALUE (the format)
  std::string date;
  bool list = false;
};

// Today's date in UTC, "YYYY-MM-DD".
std::string today_utc() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[16];
  std::strftime(text, sizeof text, "%Y-%m-%d", &tm);
  return text;
}

std::string list_text() {
  std::size_t width = 0;
  for (const ExportFormat& f : export_formats()) width = std::max(width, f.name.size());
  std::string text;
  for (const ExportFormat& f : export_formats()) {
    text += fmt::format("{:<{}}  {}\n", f.name, width, f.summary);
    for (const ExportParameter& p : f.parameters)
      text += fmt::format("{:<{}}    --param {}=...: {}\n", "", width, p.name, p.summary);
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
  with_flag_names({{"format", "--format"}}, [&] { return export_format(o.format); });
  // An output naming an input (design, --calibration, --allan; by device and inode) was refused
  // by collect_inputs before this ran.
  check_output_path(o.out);

  const Design d = load_design_arg(o.design, o.sets);
  std::map<std::string, std::string> params;
  for (const std::string& p : o.params) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == p.size())
      throw InputError("--param " + p + ": must be NAME=VALUE");
    if (!params.emplace(p.substr(0, eq), p.substr(eq + 1)).second)
      throw InputError("--param " + p + ": " + p.substr(0, eq) + " is given twice");
  }
  ExportRequest request{.design = d, .design_file = o.design, .calibration = {}, .calibration_temperature = {}, .allan_file = o.allan,
                        .inflate = 1.0, .params = std::move(params), .date = o.date.empty() ? today_utc() : o.date};
  if (!o.calibration.empty()) {
    request.calibration = load_calibration_summary(o.calibration);
    request.calibration_temperature = load_calibration_temperature(o.calibration);
  }
  if (!o.allan.empty() && !std::filesystem::is_regular_file(o.allan))
    throw InputError("--allan " + o.allan + ": no such file");
  if (!o.inflate.empty()) request.inflate = option_value("--inflate", o.inflate, Unit::none);
  const std::string text = with_flag_names({{"format", "--format"}, {"inflate", "--inflate"}, {"date", "--date"}},
                                           [&] {
                                             try {
                                               return export_text(o.format, request);
                                             } catch (const InputError& e) {
                                               if (e.parameter() == "param") throw InputError("--param " + e.detail());
                                               throw;
                                             }
                                           });
  write_output(o.out, text);
}

}  // namespace

void setup_export(CLI::App& app) {
  auto opt = std::make_shared<ExportCliOptions>();
  CLI::App* sub = app.add_subcommand("export", "Write a hand-off file of the design: BOM, schematic, SPICE, firmware header");
  sub->add_option("design", opt->design, "Design file (JSON)");
  add_set_option(sub, opt->sets);
  sub->add_option("--format", opt->format, "Export format (see --list)");
  sub->add_option("--out", opt->out, "File to write (- for stdout)");
  sub->add_option("--calibration", opt->calibration,
                  "Calibration file (calibrate --out): the measured figures, for the formats that use them");
  sub->add_option("--allan", opt->allan, "Allan result file (allan --json), for the noise formats");
  sub->add_option("--inflate", opt->inflate, "Factor on the noise figures (> 0), recorded in the file; default 1");
  sub->add_option("--param", opt->params, "A figure the format needs that the design lacks: NAME=VALUE, repeatable (--list)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub->add_option("--date", opt->date, "Date stamped into the file, YYYY-MM-DD (default: today, UTC)");
  sub->add_flag("--list", opt->list, "List the formats, one line each, and their params");
  sub->callback([opt] { run_export(*opt); });
}

}  // namespace gyrochain::cli
