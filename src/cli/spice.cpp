// `gyrochain spice DESIGN`: the ngspice deck of the design's netlist.
#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/spice.hpp"

namespace gyrochain::cli {

namespace {

struct SpiceCliOptions {
  std::string design;
  std::string ac;
  std::string tran;
  std::string rate = "100";
  std::string wrdata;
  std::string out = "-";
};

void run_spice(const SpiceCliOptions& o) {
  SpiceOptions so;
  if (!o.ac.empty()) {
    const auto p = split_colon("--ac", o.ac, 3);
    so.ac_from_hz = option_value("--ac", p[0], Unit::hertz);
    so.ac_to_hz = option_value("--ac", p[1], Unit::hertz);
    const double ppd = option_value("--ac", p[2], Unit::none);
    if (!(*so.ac_from_hz > 0.0) || *so.ac_to_hz < *so.ac_from_hz)
      throw InputError("--ac: need 0 < FROM <= TO, got \"" + o.ac + "\"");
    if (ppd < 1 || ppd > 1e6 || ppd != static_cast<double>(static_cast<long>(ppd)))
      throw InputError("--ac: points per decade must be an integer in [1, 1000000], got \"" + p[2] + "\"");
    so.ac_points_per_decade = static_cast<int>(ppd);
  }
  if (!o.tran.empty()) {
    const auto p = split_colon("--tran", o.tran, 2);
    so.tran_step_s = option_value("--tran", p[0], Unit::second);
    so.tran_stop_s = option_value("--tran", p[1], Unit::second);
    if (!(*so.tran_step_s > 0.0) || !(*so.tran_stop_s > *so.tran_step_s))
      throw InputError("--tran: need 0 < STEP < STOP, got \"" + o.tran + "\"");
  }
  so.tran_rate_dps = option_value("--rate", o.rate, Unit::dps);
  so.wrdata_file = o.wrdata;
  const Design d = load_design_arg(o.design);
  write_output(o.out, spice_deck(d, so));
}

}  // namespace

void setup_spice(CLI::App& app) {
  auto opt = std::make_shared<SpiceCliOptions>();
  CLI::App* sub = app.add_subcommand("spice", "Write the design's netlist as an ngspice deck");
  sub->add_option("design", opt->design, "Design file (JSON)")->required();
  sub->add_option("--ac", opt->ac, "AC analysis FROM:TO:PPD (Hz, Hz, points per decade)");
  sub->add_option("--tran", opt->tran, "Transient STEP:STOP (s); the rate steps 0 -> --rate over one STEP");
  sub->add_option("--rate", opt->rate, "Rate step for --tran (deg/s)")->capture_default_str();
  sub->add_option("--wrdata", opt->wrdata, "Add a .control block that runs and writes v(output) to this file");
  sub->add_option("--out", opt->out, "Deck file (- for stdout)")->capture_default_str();
  sub->callback([opt] { run_spice(*opt); });
}

}  // namespace gyrochain::cli
