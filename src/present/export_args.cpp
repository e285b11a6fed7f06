// `gyrochain export`'s options to the format's text (src/present/export_args.hpp).
#include "export_args.hpp"

#include <ctime>
#include <filesystem>
#include <map>

#include "gyrochain/calibration_file.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/export.hpp"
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
