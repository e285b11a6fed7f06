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
  with_flag_names({{"format", "--format"}}, [&] { return export_format(format); });
}

std::string export_run(const Design& d, const ExportArgs& o) {
  check_export_format(o.format);
  std::map<std::string, std::string> params;
  for (const std::string& p : o.params) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == p.size())
      throw InputError("--param " + p + ": must be NAME=VALUE");
    if (!params.emplace(p.substr(0, eq), p.substr(eq + 1)).second)
      throw InputError("--param " + p + ": " + p.substr(0, eq) + " is given twice");
  }
  ExportRequest request{.design = d, .design_file = o.design_file, .calibration = {}, .calibration_temperature = {},
                        .allan_file = o.allan, .inflate = 1.0, .params = std::move(params),
                        .date = o.date.empty() ? today_utc() : o.date};
  if (!o.calibration.empty()) {
    request.calibration = load_calibration_summary(o.calibration);
    request.calibration_temperature = load_calibration_temperature(o.calibration);
  }
  if (!o.allan.empty() && !std::filesystem::is_regular_file(o.allan))
    throw InputError("--allan " + o.allan + ": no such file");
  if (!o.inflate.empty()) request.inflate = flag_value("--inflate", o.inflate, Unit::none);
  return with_flag_names({{"format", "--format"}, {"inflate", "--inflate"}, {"date", "--date"}}, [&] {
    try {
      return export_text(o.format, request);
    } catch (const InputError& e) {
      if (e.parameter() == "param") throw InputError("--param " + e.detail());
      throw;
    }
  });
}

}  // namespace gyrochain::present
