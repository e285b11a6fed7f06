// The presentation layer raises at the request's fields, never at a CLI flag; each front end names
// the fields its own way (the CLI's flags: src/cli/flag_names.hpp) (issue 25's typed seams).
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "cli/flag_names.hpp"
#include "gyrochain/design.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/export.hpp"
#include "gyrochain/override_names.hpp"
#include "present/export_args.hpp"
#include "present/requests.hpp"
#include "test_util.hpp"

using namespace gyrochain;
using gyrochain::test::source_path;

namespace {

// The error `f` throws (FAIL when it throws none).
template <class F>
InputError error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no InputError");
  return InputError("unreachable");
}

}  // namespace

TEST_CASE("present: the response sweep is refused at its fields, named by the front end", "[present]") {
  const InputError e = error_of([] { present::response_args("10", "1", 5); });
  CHECK(e.parameter() == "from_hz");
  CHECK(e.detail() == "must not exceed to_hz (10 Hz > 1 Hz)");
  CHECK(e.location().field.find("--") == std::string::npos);
  // The CLI names both fields by its flags, as before.
  const InputError cli = error_of([] {
    present::with_flag_names(cli_flags::response,
                             [] { return present::response_args("10", "1", 5, cli_flags::response); });
  });
  CHECK(std::string(cli.what()) == "--from: must not exceed --to (10 Hz > 1 Hz)");
  CHECK(error_of([] { present::response_args("1", "10", 1); }).detail() == "1 point needs from_hz equal to to_hz");
  CHECK(error_of([] { present::response_args("1", "10", 0); }).parameter() == "points");
  CHECK(error_of([] { present::response_args("x", "10", 5); }).parameter() == "from_hz");
  CHECK(error_of([] { present::response_args("1", "10 Hz x", 5); }).parameter() == "to_hz");
}

TEST_CASE("present: simulate's profile and options are refused at their fields", "[present]") {
  const std::string profile = source_path("designs/profiles/paper_table1.json");
  CHECK(error_of([&] { present::profile_arg({.profile = profile, .duration_s = "2"}); }).parameter() == "duration_s");
  CHECK(error_of([] { present::profile_arg({.constant_dps = "abc"}); }).parameter() == "constant_dps");
  CHECK(error_of([] { present::profile_arg({.step_dps = "5", .duration_s = "0"}); }).parameter() == "duration_s");
  CHECK(error_of([] { present::profile_arg({.ramp_dps_per_s = "x"}); }).parameter() == "ramp_dps_per_s");
  CHECK(error_of([] { present::profile_arg({.sine = "5"}); }).parameter() == "sine");
  CHECK(std::string(error_of([] { present::profile_arg({}); }).what()) ==
        "no profile: give exactly one of profile, constant_dps, step_dps, ramp_dps_per_s, sine");
  CHECK(std::string(error_of([] { present::profile_arg({.constant_dps = "1", .step_dps = "1"}, cli_flags::profile); })
                        .what()) == "more than one profile: give exactly one of --profile, --constant, --step, --ramp, --sine");
  // The quick profile's own parameter (rate_dps) is the request's field here.
  const InputError rate = error_of([] {
    present::with_flag_names(cli_flags::profile, [] { return present::profile_arg({.step_dps = "1e9"}); });
  });
  CHECK(rate.parameter() == "--step");

  auto options = [](const std::string& method, const std::string& fs, const std::string& seed,
                    const std::vector<std::string>& off) {
    return [=] { present::simulation_options_arg(method, fs, seed, "typ", false, off); };
  };
  CHECK(error_of(options("rk4", "", "1", {})).parameter() == "method");
  CHECK(error_of([] { present::simulation_options_arg("exact", "", "1", "mean", false, {}); }).parameter() ==
        "self_test_column");
  CHECK(error_of(options("exact", "0", "1", {})).parameter() == "sample_rate_hz");
  CHECK(error_of(options("exact", "", "-1", {})).parameter() == "seed");
  CHECK(error_of(options("exact", "", "1", {"white_noise,bogus"})).parameter() == "off");
  CHECK(std::string(error_of([&] {
          present::with_flag_names(cli_flags::simulation, options("exact", "", "1", {"bogus"}));
        }).what())
            .rfind("--off: unknown effect \"bogus\"", 0) == 0);
}

TEST_CASE("present: a design's change is refused at the field set, the CLI writing the item after its flag",
          "[present]") {
  const std::string d = source_path("designs/adxrs150.json");
  const InputError e = error_of([&] { present::design_arg(d, {"cout"}); });
  CHECK(e.parameter() == "set");
  CHECK(e.detail() == "cout: expected NAME=VALUE (e.g. cout=27n)");
  const InputError cli =
      error_of([&] { present::with_flag_names(cli_flags::design_sets, [&] { return present::design_arg(d, {"cout"}); }); });
  CHECK(std::string(cli.what()) == "--set cout: expected NAME=VALUE (e.g. cout=27n)");
}

TEST_CASE("present: export's request is refused at its fields, its fixes in the front end's words", "[present]") {
  const Chain d = make_chain(load_design(source_path("designs/adxrs150.json")));
  auto run = [&](present::ExportArgs a) { return [&d, a] { present::export_run(d, a); }; };
  const InputError allan = error_of(run({.format = "bom-csv", .allan_file = "no/such.json"}));
  CHECK(allan.parameter() == "allan_file");
  CHECK(allan.detail() == "no/such.json: no such file");
  CHECK(std::string(error_of([&] { present::with_flag_names(cli_flags::export_args, run({.format = "bom-csv",
                                                                                         .allan_file = "no/such.json"})); })
                        .what()) == "--allan no/such.json: no such file");
  CHECK(error_of(run({.format = "bom-csv", .params = {"x"}})).parameter() == "param");
  CHECK(error_of(run({.format = "bom-csv", .inflate = "abc"})).parameter() == "inflate");
  CHECK(error_of([] { present::check_export_format("nope"); }).parameter() == "format");
  // A noise format without a rate: the library's fix names the request's fields, or the CLI's words.
  const InputError rate = error_of(run({.format = "gazebo"}));
  CHECK(rate.parameter() == "format");
  CHECK_THAT(rate.detail(), Catch::Contains("give allan_file (its record's rate) or param update_rate_hz=RATE (Hz)"));
  CHECK(rate.detail().find("--") == std::string::npos);
  const InputError cli_rate = error_of(run({.format = "gazebo",
                                            .allan_file_words = cli_flags::export_allan_words,
                                            .param_words = cli_flags::export_param_words}));
  CHECK_THAT(cli_rate.detail(), Catch::Contains("give --allan FILE (its record's rate) or --set update_rate_hz=RATE (Hz)"));
  // A figure the design lacks (the gyro's K): the same.
  CHECK_THAT(error_of(run({.format = "kalibr"})).detail(),
             Catch::Contains("give allan_file with it identified, or param gyroscope_random_walk=VALUE"));
}

TEST_CASE("present: an ADC code out of range is refused at its file, line and column", "[present]") {
  AdcSpec adc;
  adc.bits = 12;
  const Location at{.file = "r.csv", .line = 7, .column_name = "adc_code"};
  CHECK(present::code_volts_at(adc, 4095, at, "") == Approx(5.0 * 4095 / 4096));
  const InputError e = error_of([&] { present::code_volts_at(adc, 5000, at, " (fix)"); });
  CHECK(e.location().file == "r.csv");
  CHECK(e.location().line == 7);
  CHECK(e.location().column_name == "adc_code");
  CHECK(std::string(e.what()).rfind("r.csv: line 7 (adc_code): ", 0) == 0);
  CHECK(e.detail().ends_with(" (fix)"));
}

// export's --set (issue 28): each item goes to the design or to the format by its name. The two
// name sets meet nowhere on the shipped designs (every format's figures against every design's
// override names); a design's own element named as a figure is refused as ambiguous, a name in
// neither is refused listing both.
TEST_CASE("export --set splits the design's changes from the format's figures", "[present]") {
  int designs = 0, figures = 0;
  for (const auto& entry : std::filesystem::directory_iterator(source_path("designs"))) {
    if (entry.path().extension() != ".json") continue;
    const Design d = load_design(entry.path().string());
    ++designs;
    for (const ExportFormat& f : export_formats())
      for (const ExportParameter& p : f.parameters) {
        INFO(entry.path().filename().string() << ": " << f.name << "'s " << p.name);
        CHECK_FALSE(is_override_name(d, p.name));
        ++figures;
      }
  }
  CHECK(designs >= 10);
  CHECK(figures > 10 * designs);

  const Design d = load_design(source_path("designs/adxrs150_adc.json"));
  const present::ExportSets s =
      present::export_sets(d, "kalibr", {"cout=27n", "accelerometer_noise_density=0.002", "RAA.tolerance_percent=5",
                                         "update_rate_hz=200", "adc.bits=16"});
  CHECK(s.design == std::vector<std::string>{"cout=27n", "RAA.tolerance_percent=5", "adc.bits=16"});
  CHECK(s.params == std::vector<std::string>{"accelerometer_noise_density=0.002", "update_rate_hz=200"});
  CHECK(is_override_name(d, "raa"));  // stage elements by name, any case
  CHECK(is_override_name(d, "part.supply_v"));
  CHECK_FALSE(is_override_name(d, "update_rate_hz"));

  const InputError unknown = error_of([&] { present::export_sets(d, "px4", {"acc_n=1"}); });
  CHECK(unknown.location().field == "set");
  CHECK(std::string(unknown.detail()).find("acc_n=1: unknown name \"acc_n\" (the design takes cmid, cout,") == 0);
  CHECK(std::string(unknown.detail()).find("; the format px4 takes ekf_step_s)") != std::string::npos);

  const Design named = load_design(source_path("tests/data/export_stage_named_package.json"));
  CHECK(is_override_name(named, "package"));
  const InputError both = error_of([&] { present::export_sets(named, "bom-csv", {"package=0805"}); });
  CHECK(std::string(both.detail()).find("package names both an element of the design") != std::string::npos);
  CHECK(present::export_sets(named, "px4", {"package=22k"}).design == std::vector<std::string>{"package=22k"});
}
