// `gyrochain step DESIGN`: step-response metrics, simulated and from the transfer function.
#include <memory>

#include <fmt/core.h>

#include "commands.hpp"
#include "common.hpp"
#include "json_out.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/chain.hpp"
#include "gyrochain/step.hpp"

namespace gyrochain::cli {

using namespace gyrochain::present;  // the presentation layer's builders (json_out.hpp)

namespace {

struct StepOptions {
  std::string design;
  std::vector<std::string> sets;  // --set NAME=VALUE
  std::string rate = "100";
  std::string fs;
  bool json = false;
};

void run_step(const StepOptions& o) {
  const double rate = option_value("--rate", o.rate, Unit::dps);
  const double fs = o.fs.empty() ? 0.0 : option_value("--fs", o.fs, Unit::hertz);
  if (!o.fs.empty() && !(fs > 0.0)) throw InputError("--fs: must be > 0 Hz, got \"" + o.fs + "\"");
  const Design d = load_design_arg(o.design, o.sets);
  const StepComparison s =
      with_flag_names({{"rate_dps", "--rate"}, {"sample_rate_hz", "--fs"}}, [&] { return step_response(make_chain(d), rate, fs); });
  if (o.json) {
    print_json(step_json(d, s));
    return;
  }
  std::string t = fmt::format("design {}: step 0 -> {} deg/s, output {:.6f} V -> {:.6f} V\n", d.name, s.rate_dps,
                              s.initial_v, s.final_v);
  t += fmt::format("{:<22} {:>16} {:>16}\n", "", "simulated", "analytic");
  t += fmt::format("{:<22} {:>16.9g} {:>16.9g}\n", "rise_time_s (10-90%)", s.simulated.rise_time_s, s.analytic.rise_time_s);
  t += fmt::format("{:<22} {:>16.9g} {:>16.9g}\n", "settling_time_s (2%)", s.simulated.settling_time_s,
                   s.analytic.settling_time_s);
  t += fmt::format("{:<22} {:>16.6g} {:>16.6g}\n", "overshoot_percent", s.simulated.overshoot_percent,
                   s.analytic.overshoot_percent);
  t += fmt::format("{:<22} {:>16.9g} {:>16.9g}\n", "delay_s (50%)", s.simulated.delay_s, s.analytic.delay_s);
  t += fmt::format("simulated: exact FOH at {} Hz (the step is a ramp over the first sample); analytic: {}\n",
                   s.sample_rate_hz, to_string(s.analytic_method));
  for (const std::string& w : s.warnings) t += "warning: " + w + "\n";
  print(t);
}

}  // namespace

void setup_step(CLI::App& app) {
  auto opt = std::make_shared<StepOptions>();
  CLI::App* sub = app.add_subcommand("step", "Step-response metrics: simulated and from the transfer function");
  sub->add_option("design", opt->design, "Design file (JSON)")->required();
  add_set_option(sub, opt->sets);
  sub->add_option("--rate", opt->rate, "Rate step (deg/s)")->capture_default_str();
  sub->add_option("--fs", opt->fs, "Sample rate of the simulated step (Hz, default 100k)");
  sub->add_flag("--json", opt->json, "Print the metrics as JSON");
  sub->callback([opt] { run_step(*opt); });
}

}  // namespace gyrochain::cli
