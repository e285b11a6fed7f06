// The arguments of cout, rnull --range, range and tolerance as the user types them, checked once,
// and the calculator runs whose errors name the request's field (bandwidth_hz, range_dps, ...) or
// the file: each front end names the field its own way (the CLI by its flag, with_flag_names; the
// page by its form's words). Shared by the CLI
// (src/cli/cmd_cout.cpp, cmd_rnull.cpp, cmd_range.cpp, cmd_tolerance.cpp, cmd_design.cpp) and
// the page (src/web/bindings.cpp), so both give the same message for the same input (the
// rated-range warning, Eq. 1.16, is the library's).
#pragma once

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

#include "gyrochain/allan.hpp"
#include "gyrochain/bom.hpp"
#include "gyrochain/calibrate.hpp"
#include "gyrochain/design.hpp"
#include "gyrochain/designer.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/eseries.hpp"
#include "gyrochain/profile.hpp"
#include "gyrochain/rate_conversion.hpp"
#include "gyrochain/requirements.hpp"
#include "gyrochain/simulate.hpp"
#include "gyrochain/synthesis.hpp"
#include "gyrochain/tolerance.hpp"
#include "gyrochain/transfer.hpp"
#include "gyrochain/units.hpp"

namespace gyrochain::present {

/// A library parameter or request field and the name a front end knows it by.
struct FlagName {
  const char* parameter;  ///< the library's name or the request's field (InputError::parameter())
  const char* flag;       ///< the front end's, e.g. the CLI's "--fs"
  /// The error's detail starts with the item the flag was given ("cout=27n: what"), which the CLI
  /// writes after the flag and a space ("--set cout=27n: what"), not after a colon.
  bool item = false;
};

/// A front end's names for a request's fields (the CLI's: src/cli/flag_names.hpp). A field not
/// in it is named by itself.
using FieldNames = std::span<const FlagName>;

/// The name of `field` in `names`, or `field` itself when it is not there.
std::string name_of(FieldNames names, const std::string& field);

/// Run `f`; an InputError about one of `flags`' parameters is rethrown naming the flag instead
/// ("--fs: detail", the flag as its location's field; "--set cout=27n: what" for an item's flag),
/// as a user of the CLI (or of the Python module, which gives the CLI's messages) knows it. Other
/// errors pass unchanged.
template <class F>
decltype(auto) with_flag_names(FieldNames flags, F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    for (const FlagName& n : flags) {
      if (e.parameter().empty() || e.parameter() != n.parameter) continue;
      if (n.item) throw InputError(std::string(n.flag) + " " + e.detail());
      throw InputError(Location{.field = n.flag}, e.detail());
    }
    throw;
  }
}
template <class F>
decltype(auto) with_flag_names(std::initializer_list<FlagName> flags, F&& f) {
  return with_flag_names(FieldNames(flags.begin(), flags.size()), std::forward<F>(f));
}

/// A calculator's refusal that the request's `force` field overrides (rnull's range, range's fit):
/// an InputError at the request's field whose detail is the refusal alone. Each front end names its
/// own override: the CLI adds "; --force designs it anyway" (rnull) or "; --force fits it anyway"
/// (range); the page, which has no such control, says nothing more (its error object carries
/// "forceable": true).
class ForceableRefusal : public InputError {
 public:
  using InputError::InputError;
};

/// A value given for `flag` in engineering notation ("22n", "4k7") and `unit`.
/// @throws InputError "FLAG: <parse_value's message>".
double flag_value(const std::string& flag, const std::string& text, Unit unit);

/// "A:B" (or "A:B:C") split into `parts` texts. @throws InputError "FLAG: expected A:B, got ...".
std::vector<std::string> split_colon(const std::string& flag, const std::string& text, std::size_t parts);

/// A preferred-value series by name (E6 ... E192). @throws InputError "series: ...".
ESeries series_arg(const std::string& text);

/// `cout --bandwidth B`: the target bandwidth (Hz), > 0. @throws InputError "bandwidth_hz: ...".
double cout_bandwidth_arg(const std::string& text);

/// design_cout with its errors named by the field bandwidth_hz.
CoutDesign run_cout(const Design& design, double target_hz, ESeries series);

/// `rnull --range MIN:MAX` into q: MIN < MAX (deg/s), the span containing 0.
/// @throws InputError "range_dps: ...".
void rnull_range_arg(RnullRequest& q, const std::string& range_text);

/// design_rnull with the field range_dps for its range refusals.
/// @throws ForceableRefusal "range_dps: ..." for the refusals `q.force` overrides; with
///         `q.force`, InputError "range_dps: ..." (a range no REXT builds).
RnullDesign run_rnull(const Design& design, const RnullRequest& q);

/// `range --rext OHMS` into q (> 0 ohm). @throws InputError "rext_ohm: ...".
void range_rext_arg(RangeRequest& q, const std::string& text);

/// `range --full-scale DPS` into q (> 0 deg/s). @throws InputError "full_scale_dps: ...".
void range_full_scale_arg(RangeRequest& q, const std::string& text);

/// design_range with its refusals named by the field rext_ohm or full_scale_dps.
/// @throws ForceableRefusal for the refusals of the fit (Eq. 1.11) that `q.force` overrides.
RangeDesign run_range(const Design& design, const RangeRequest& q);

/// `--seed N` of simulate and tolerance: digits only, in [0, 2^64 - 1] (CLI11 would wrap "-1").
/// @throws InputError "seed: must be an integer in [0, 18446744073709551615], got ...".
std::uint64_t seed_arg(const std::string& text);

/// `tolerance --trials N`: an integer in [1, max_tolerance_trials]. @throws InputError "trials: ...".
long long tolerance_trials_arg(const std::string& text);

/// `tolerance --spec NAME=LO:HI` (LO or HI may be empty, not both). @throws InputError "spec: ...".
ToleranceSpec tolerance_spec_arg(const std::string& text);

/// `gyrochain design`'s synthesis: synthesize_design, refusing a best design that still misses
/// a requirement. @throws InputError "FILE: no design meets every requirement; the best found
/// misses KEY ACHIEVED (limit TARGET), ..." (and synthesize_design's own refusals).
/// `progress`: synthesize_design's.
Synthesis run_design(const Requirements& req, const std::function<void(long long, long long)>& progress = {});

/// simulate's profile as the user gives it: a profile file, or one quick profile with its
/// duration (text as typed, engineering suffixes allowed; empty when not given). The members are
/// the request's fields, and its errors name them: "profile", "constant_dps", "step_dps",
/// "ramp_dps_per_s", "sine" (AMPLITUDE_DPS:FREQUENCY_HZ) and "duration_s".
struct ProfileArgs {
  std::string profile, constant_dps, step_dps, ramp_dps_per_s, sine, duration_s;
};

/// The profile of `args`: exactly one of them, the quick ones 10 s long unless duration_s says.
/// `names`: the front end's names of the fields, for the refusal that lists them.
/// @throws InputError "no profile: give exactly one of profile, constant_dps, ..." (each field
///         by its name in `names`) / "more than one profile: ...", "duration_s: ...", or the quick
///         profile's refusals at its field.
Profile profile_arg(const ProfileArgs& args, FieldNames names = {});

/// The request's effects to turn off ("off": comma lists of effect names), turned off in `effects`.
/// @throws InputError "off: unknown effect ..." naming the effects there are.
void effects_off_arg(Effects& effects, const std::vector<std::string>& items);

/// A design named by the user, with its changes NAME=VALUE applied (load_design_with).
/// @throws InputError naming the file, or at the field "set" with the detail "NAME=VALUE: /pointer: what"
///         (the CLI's "--set NAME=VALUE: ...": cli_flags::design_sets).
Design design_arg(const std::string& path, const std::vector<std::string>& sets = {});

/// simulate's run options as typed: method (exact or odeint), sample_rate_hz (empty: the
/// default), seed, self_test_column, no_noise and the off lists.
/// @throws InputError at the field: "method", "sample_rate_hz", "seed", "self_test_column", "off".
SimulationOptions simulation_options_arg(const std::string& method, const std::string& fs, const std::string& seed,
                                         const std::string& self_test_column, bool no_noise,
                                         const std::vector<std::string>& off);

/// response's sweep as typed: from_hz, to_hz (Hz) and points, checked.
struct ResponseArgs {
  double from_hz = 0.0;
  double to_hz = 0.0;
  long points = 0;
};

/// The sweep of `from`, `to` (Hz, engineering suffixes allowed) and `points`, checked as sweep()
/// checks it, at the fields from_hz, to_hz and points. `names`: the front end's names of the
/// fields, for the two refusals that name another field ("from_hz: must not exceed to_hz ...").
/// @throws InputError "from_hz: ...", "to_hz: ...", "points: ...".
ResponseArgs response_args(const std::string& from, const std::string& to, long points, FieldNames names = {});

/// sweep(tf, ...) over `args`; its refusals are at sweep()'s parameters, the fields' names.
std::vector<ResponsePoint> run_response(const Transfer& tf, const ResponseArgs& args);

/// The refusal of readings with no null (no zero-rate reading, and none given): at `file` and the
/// field null_v, "no null: the readings have no zero-rate reading; FIX", where `fix` is the front
/// end's way to give one (the CLI's "give --null V or --design D").
InputError no_null_error(const std::string& file, const std::string& fix);

/// calibrate(readings, options), with the library's missing-null refusal as no_null_error(file, fix).
/// @throws InputError no_null_error's, and calibrate's own.
Calibration run_calibration(const Readings& readings, const CalibrationOptions& options, const std::string& file,
                            const std::string& fix);

/// A reading's ADC code in volts through `adc` (Eq. 4.12), its refusal at `where` (the file, the
/// line and the code column's name, as the CSV reader names a bad value) with `fix` after the
/// detail (the CLI's " (--codes, the ADC of D)").
/// @throws InputError at `where`: volts_of_code's refusal of a code outside the ADC's range.
double code_volts_at(const AdcSpec& adc, double code, const Location& where, const std::string& fix);

/// An Allan column read with no conversion must hold deg/s: a column named in the project's unit
/// suffixes for volts (`_v`) or ADC codes (`code`) is refused, never read as deg/s (N came out 80
/// times too small). `volts_fix` and `codes_fix` are the front end's way to convert such a column
/// (the CLI's: "convert it with --design D ..."; the page's: its design checkbox).
/// @throws InputError at the field "column": "\"C\" holds volts, not deg/s: VOLTS_FIX".
void check_rate_column(const std::string& column, const std::string& volts_fix, const std::string& codes_fix);

/// The Allan request's per_decade: 0 (octaves) or 1 to 1000. @throws InputError "per_decade: ...".
int allan_per_decade(long long per_decade);

/// The Allan request's taus: empty (the default grid), "all", "octave", "decade" (1, 2, 4 per
/// decade, as Stable32) or a comma-separated list of taus in s (suffixes allowed, e.g. 10m),
/// checked against the record later by allan_grid. A front end that has both taus and a
/// per-decade count refuses the two together itself (the CLI: "--taus: give either it or
/// --per-decade, not both"). @throws InputError "taus: ..." for an empty item or a bad value.
AllanTaus allan_taus(const std::string& taus);

}  // namespace gyrochain::present
