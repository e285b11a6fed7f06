// gyrochain CLI entry point: wires the subcommands and maps errors to exit codes.
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "commands.hpp"
#include "inputs.hpp"
#include "interrupt.hpp"
#include "common.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/version.hpp"
#include "edit_distance.hpp"

namespace {

// The message on one line, with no control character left to act on the terminal.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return gyrochain::cli::escape_controls(s);
}

int fail(const std::string& what, int code) {
  std::fprintf(stderr, "gyrochain: error: %s\n", one_line(what).c_str());
  return code;
}

// The first "--flag" on the command line that the subcommand does not have, as "unknown option
// --bandwith (did you mean --bandwidth?)"; "" when every flag is known. CLI11 reports such a typo
// as a missing required option, or in its own words; this names the typo, with the nearest of
// the subcommand's own options (within an edit distance of a third of its length, at least 2).
std::string unknown_flag(CLI::App& app, int argc, char** argv) {
  if (argc < 2) return "";
  CLI::App* sub = nullptr;
  try {
    sub = app.get_subcommand(argv[1]);
  } catch (const CLI::OptionNotFound&) {
    return "";
  }
  std::vector<std::string> names;
  for (const CLI::Option* opt : sub->get_options())
    for (const std::string& n : opt->get_lnames()) names.push_back("--" + n);
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;
    if (arg.size() < 3 || arg.compare(0, 2, "--") != 0) continue;
    const std::string flag = arg.substr(0, arg.find('='));
    if (std::find(names.begin(), names.end(), flag) != names.end()) continue;
    std::string best;
    std::size_t best_d = std::max<std::size_t>(2, (flag.size() - 2) / 3) + 1;
    for (const std::string& n : names)
      if (const std::size_t d = gyrochain::detail::edit_distance(flag, n); d < best_d) best = n, best_d = d;
    return "unknown option " + flag + " of " + sub->get_name() +
           (best.empty() ? " (gyrochain " + sub->get_name() + " --help lists them)" : " (did you mean " + best + "?)");
  }
  return "";
}

// CLI11's "Could not convert: --points = many" for an option typed as a whole number (response's
// --points, tolerance's --threads, allan's --per-decade, report's --trials), in the words
// gyrochain's own readers use: "--points: must be an integer, got "many"". It asks each option of
// the parsed subcommand whether its text reads as its type, so no message text is parsed; ""
// when none is found (CLI11's words stand).
std::string conversion_text(CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands())
    for (const CLI::Option* opt : sub->get_options()) {
      const std::string type = opt->get_type_name();
      const bool is_unsigned = type == "UINT";
      if (!is_unsigned && type != "INT") continue;
      for (const std::string& v : opt->results()) {
        long long n = 0;
        const char* end = v.data() + v.size();
        const auto [ptr, ec] = std::from_chars(v.data(), end, n);
        if (ec == std::errc() && ptr == end && !(is_unsigned && n < 0)) continue;
        const std::string flag = opt->get_lnames().empty() ? opt->get_name() : "--" + opt->get_lnames().front();
        return flag + ": must be " + (is_unsigned ? "an integer >= 0" : "an integer") + ", got \"" + v + "\"";
      }
    }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gyrochain: design calculator for the analog signal chain of MEMS rate gyros "
               "(ADXRS150 family)",
               "gyrochain"};
  app.require_subcommand(1);
  gyrochain::cli::install_interrupt_handlers();
  app.set_version_flag("--version", std::string("gyrochain ") + gyrochain::version);
  gyrochain::cli::setup_info(app);
  gyrochain::cli::setup_response(app);
  gyrochain::cli::setup_spice(app);
  gyrochain::cli::setup_cout(app);
  gyrochain::cli::setup_rnull(app);
  gyrochain::cli::setup_range(app);
  gyrochain::cli::setup_tolerance(app);
  gyrochain::cli::setup_calibrate(app);
  gyrochain::cli::setup_allan(app);
  gyrochain::cli::setup_simulate(app);
  gyrochain::cli::setup_step(app);
  gyrochain::cli::setup_report(app);
  gyrochain::cli::setup_design(app);
  gyrochain::cli::setup_export(app);
  // Once the command line is parsed and before the subcommand runs: the files it reads, which no
  // output may replace.
  app.parse_complete_callback([&app] { gyrochain::cli::collect_inputs(app); });
  std::string known;
  bool found = false;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    known += (known.empty() ? "" : ", ") + sub->get_name();
    found = found || (argc > 1 && sub->get_name() == argv[1]);
  }
  if (argc > 1 && argv[1][0] != '-' && !found)
    return fail(std::string("unknown subcommand \"") + argv[1] + "\" (one of: " + known + ")", 2);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ConversionError& e) {
    const std::string text = conversion_text(app);
    return fail(text.empty() ? std::string(e.what()) : text, 2);
  } catch (const CLI::ParseError& e) {
    // No subcommand at all: say which there are, as for an unknown one (CLI11's own words name
    // no fix).
    if (app.get_subcommands().empty())
      return fail("a subcommand is required (one of: " + known + "); gyrochain --help describes them", 2);
    // A typo'd flag first: CLI11 may report it as a missing required option instead.
    const std::string typo = unknown_flag(app, argc, argv);
    return fail(typo.empty() ? std::string(e.what()) : typo, 2);
  } catch (const gyrochain::Error& e) {
    return fail(e.what(), e.exit_code());
  } catch (const std::bad_alloc&) {
    return fail("out of memory", 3);
  } catch (const std::exception& e) {
    return fail(std::string("internal error: ") + e.what(), 4);
  }
  return 0;
}
