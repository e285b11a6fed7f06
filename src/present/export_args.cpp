// `gyrochain export`'s options to the format's text (src/present/export_args.hpp).
#include "export_args.hpp"

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <map>

#include "gyrochain/calibration_file.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/export.hpp"
#include "gyrochain/override_names.hpp"
#include "requests.hpp"

namespace gyrochain::present {

std::string today_utc() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[16];
  std::strftime(text, sizeof text, "%Y-%m-%d", &tm);
  return text;
}

void check_export_format(const std::string& format) {
  export_format(format);
}

ExportSets export_sets(const Design& plain, const std::string& format, const std::vector<std::string>& sets) {
  const ExportFormat& f = export_format(format);
  std::string figures;
  for (const ExportParameter& p : f.parameters) figures += (figures.empty() ? "" : ", ") + p.name;
  ExportSets out;
  for (const std::string& s : sets) {
    const DesignOverride o = parse_override(s);  // "set": NAME=VALUE, neither side empty
    const bool figure =
        std::any_of(f.parameters.begin(), f.parameters.end(), [&](const ExportParameter& p) { return p.name == o.name; });
    const bool design = is_override_name(plain, o.name);
    if (figure && design)
      throw InputError("set", s + ": " + o.name + " names both an element of the design " + plain.name +
                                  " and the format " + f.name + "'s figure " + o.name +
                                  "; rename the element in the design file");
    if (figure) out.params.push_back(s);
    else if (design) out.design.push_back(s);
    else
      throw InputError("set", s + ": unknown name \"" + o.name + "\" (the design takes " + override_names(plain) +
                                  "; the format " + f.name + " takes " +
                                  (figures.empty() ? std::string("no figures") : figures) + ")");
  }
  return out;
}

std::string export_run(const Chain& chain, const ExportArgs& o) {
  check_export_format(o.format);
  std::map<std::string, std::string> params;
  for (const std::string& p : o.params) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == p.size())
      throw InputError("param", p + ": must be NAME=VALUE");
    if (!params.emplace(p.substr(0, eq), p.substr(eq + 1)).second)
      throw InputError("param", p + ": " + p.substr(0, eq) + " is given twice");
  }
  ExportRequest request{.chain = chain, .design_file = o.design_file, .calibration = {}, .calibration_temperature = {},
                        .allan_file = o.allan_file, .inflate = 1.0, .params = std::move(params),
                        .date = o.date.empty() ? today_utc() : o.date, .allan_file_words = o.allan_file_words,
                        .param_words = o.param_words};
  if (!o.calibration.empty()) {
    request.calibration = load_calibration_summary(o.calibration);
    request.calibration_temperature = load_calibration_temperature(o.calibration);
  }
  if (!o.allan_file.empty() && !std::filesystem::is_regular_file(o.allan_file))
    throw InputError("allan_file", o.allan_file + ": no such file");
  if (!o.inflate.empty()) request.inflate = flag_value("inflate", o.inflate, Unit::none);
  return export_text(o.format, request);
}

}  // namespace gyrochain::present
