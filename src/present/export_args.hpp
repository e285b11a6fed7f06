// `gyrochain export`'s request as the user types it, checked and run once: shared by the CLI
// (src/cli/cmd_export.cpp) and the Python module's export(), so that both give the same text and
// the same message for the same input.
#pragma once

#include <string>
#include <vector>

#include "gyrochain/design.hpp"

namespace gyrochain::present {

/// The options of `gyrochain export` but --out and --list, as typed.
struct ExportArgs {
  std::string design_file;          ///< the design file as given (cited in the output)
  std::string format;               ///< --format
  std::string calibration;          ///< --calibration FILE, "" if none
  std::string allan;                ///< --allan FILE, "" if none
  std::string inflate;              ///< --inflate K, "" for 1
  std::vector<std::string> params;  ///< --param NAME=VALUE, as typed
  std::string date;                 ///< --date, "" for today (UTC)
};

/// Today's date in UTC, "YYYY-MM-DD".
std::string today_utc();

/// The format's name checked (an unknown one named with --format) before anything is read.
/// @throws InputError "--format: ...".
void check_export_format(const std::string& format);

/// The text of `args.format` for `design` (already loaded with its --set changes).
/// @throws InputError naming the flag (--format, --inflate, --date, --param, --allan) or the file.
std::string export_run(const Design& design, const ExportArgs& args);

}  // namespace gyrochain::present
