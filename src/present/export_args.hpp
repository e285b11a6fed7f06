// `gyrochain export`'s request as the user types it, checked and run once: shared by the CLI
// (src/cli/cmd_export.cpp) and the Python module's export(), so that both give the same text and
// the same message for the same input.
#pragma once

#include <string>
#include <vector>

#include "gyrochain/chain.hpp"
#include "gyrochain/design.hpp"
#include "requests.hpp"

namespace gyrochain::present {

/// The request of `gyrochain export` but its output, as typed. Its errors name these fields
/// ("format", "inflate", "date"; "allan_file" and "param" with the item first: "FILE: no such
/// file", "NAME=VALUE: ..."), and each front end names them its own way (cli_flags::export_args).
struct ExportArgs {
  std::string design_file;          ///< the design file as given (cited in the output)
  std::string format;               ///< the format's name
  std::string calibration;          ///< a calibration file (calibrate --out), "" if none
  std::string allan_file;           ///< an Allan result file (allan --json), "" if none
  std::string inflate;              ///< the factor on the noise figures, "" for 1
  std::vector<std::string> params;  ///< figures given by hand, NAME=VALUE, as typed (each a "param")
  std::string date;                 ///< YYYY-MM-DD, "" for today (UTC)
  /// How the front end names allan_file and a param in the fix a refusal gives (the CLI's
  /// "--allan FILE", "--set"): ExportRequest's words.
  std::string allan_file_words = "allan_file";
  std::string param_words = "param";
};

/// export's --set items split by their NAME: the design's changes (a name is_override_name
/// takes) and the format's figures (a name the format declares, ExportArgs::params).
struct ExportSets {
  std::vector<std::string> design;  ///< NAME=VALUE for design_arg
  std::vector<std::string> params;  ///< NAME=VALUE for ExportArgs::params
};

/// Split `sets` (NAME=VALUE, as typed) between the design `plain` (loaded without them) and the
/// format `format`'s declared figures. The two name sets meet on no shipped design
/// (tests/present_test.cpp); a design's own stage element named as a figure of the format is refused.
/// @throws InputError("set", "NAME=VALUE: ...") for an item without NAME=VALUE, a name in
///         neither set (listing both) or in both (saying which element).
ExportSets export_sets(const Design& plain, const std::string& format, const std::vector<std::string>& sets);

/// Today's date in UTC, "YYYY-MM-DD".
std::string today_utc();

/// The format's name checked before anything is read. @throws InputError "format: ...".
void check_export_format(const std::string& format);

/// The text of `args.format` for `chain`, the chain of the design already loaded with its --set
/// changes (derived once by the front end; no format derives its own).
/// @throws InputError at a field of ExportArgs (format, inflate, date, param, allan_file) or the file.
std::string export_run(const Chain& chain, const ExportArgs& args);

}  // namespace gyrochain::present
