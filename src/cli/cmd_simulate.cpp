// `gyrochain simulate DESIGN`: time simulation driven by a rate profile; trace, readings, summary.
#include <memory>

#include <fmt/core.h>

#include "commands.hpp"
#include "common.hpp"
#include "inputs.hpp"
#include "present/json_out.hpp"
#include "present/requests.hpp"
#include "gyrochain/chain.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/imu_log.hpp"
#include "gyrochain/rate_conversion.hpp"
#include "gyrochain/transfer.hpp"
#include "gyrochain/profile.hpp"
#include "gyrochain/simulate.hpp"
#include "gyrochain/trace_csv.hpp"

namespace gyrochain::cli {

namespace {

struct SimulateOptions {
  std::string design;
  std::vector<std::string> sets;  // --set NAME=VALUE
  std::string profile, constant, step, ramp, sine;
  std::string duration;
  std::string fs;
  std::string seed = "1";
  std::string method = "exact";
  std::string self_test_column = "typ";
  bool no_noise = false;
  std::vector<std::string> off;
  std::string out, readings;
  std::string format = "csv";
  bool json = false;
};

// The trace as an EuRoC or Kalibr log: the rate a user reads from the output, (v - null)/S
// (Eq. 6.10), of three runs of the chain (seeds seed, seed + 1, seed + 2) for the x, y, z axes.
std::string imu_trace(ImuLogFormat format, const Chain& chain, const Profile& profile, const SimulationOptions& so,
                      const SimulationResult& x) {
  const double null_v = chain.dc_output_at_rest()(0);  // the summary's null and sensitivity (Eq. 2.6)
  const RateConversion volts = volts_by_design(chain.dc_output_at_unit_rate()(0) - null_v, null_v);
  std::vector<std::vector<double>> gyro;
  for (std::uint64_t k = 0; k < 3; ++k) {
    SimulationOptions one = so;
    one.seed = so.seed + k;
    std::vector<double> v =
        k == 0 ? x.trace.output_v
               : with_flag_names(cli_flags::simulation_run, [&] { return simulate(chain, profile, one); }).trace.output_v;
    apply_conversion(volts, v);
    gyro.push_back(std::move(v));
  }
  return imu_log_csv(format, x.trace.sample_rate_hz, gyro);
}

void run_simulate(const SimulateOptions& o) {
  if (o.out == "-" && o.json) throw InputError("--out -: the trace goes to stdout, so --json cannot be used with it");
  if (o.out == "-" && o.readings == "-") throw InputError("--readings -: --out - already writes to stdout");
  if (o.readings == "-" && o.json) throw InputError("--readings -: cannot be combined with --json");
  const SimulationOptions so = with_flag_names(cli_flags::simulation, [&] {
    return present::simulation_options_arg(o.method, o.fs, o.seed, o.self_test_column, o.no_noise, o.off);
  });
  const Profile profile = with_flag_names(cli_flags::profile, [&] {
    return present::profile_arg({o.profile, o.constant, o.step, o.ramp, o.sine, o.duration}, cli_flags::profile);
  });
  if (!o.readings.empty() && profile.kind != ProfileKind::schedule)
    throw InputError(std::string("--readings: only a schedule profile has readings; this one is a \"") +
                     to_string(profile.kind) + "\"");
  const bool imu = o.format != "csv";
  if (imu && o.format != "euroc" && o.format != "kalibr")
    throw InputError("--format: must be csv, euroc or kalibr, got \"" + o.format + "\"");
  if (imu && o.out.empty()) throw InputError("--format " + o.format + ": writes the --out FILE; give one");
  if (imu && o.out == "-")
    throw InputError("--out -: --format " + o.format + " writes a log file, not standard output; give a file name");
  const Design d = load_design_arg(o.design, o.sets);
  const Chain chain = make_chain(d);  // derived once: the run, the log's other axes and its conversion
  const SimulationResult r = with_flag_names(cli_flags::simulation_run, [&] { return simulate(chain, profile, so); });

  if (!o.readings.empty() && !o.out.empty()) {  // both paths checked before either file is written
    check_output_path(o.readings);
    check_output_path(o.out);
  }
  // The y and z runs of a log are made before any file is written.
  const std::string log =
      imu ? imu_trace(o.format == "euroc" ? ImuLogFormat::euroc : ImuLogFormat::kalibr, chain, profile, so, r) : "";
  if (!o.readings.empty()) write_output(o.readings, readings_csv(r.readings));
  if (imu)
    write_output(o.out, log);
  else if (!o.out.empty())  // streamed in 256 KiB pieces: the 10^6-sample trace is 34 MB of text
    write_output_stream(o.out, [&r](const std::function<void(std::string_view)>& sink) { write_trace_csv(r.trace, sink); });
  if (o.out == "-" || o.readings == "-") return;
  if (o.json) {
    print_json(present::simulate_json(d, profile, r));
    return;
  }
  std::string text = fmt::format(
      "design {}, profile {} ({}), {} samples at {} Hz over {} s, method {} ({}), seed {}\nclipped samples: {}\n",
      d.name, profile.name, to_string(profile.kind), r.samples, r.trace.sample_rate_hz, r.duration_s,
      to_string(r.method), to_string(r.stepper), r.seed, r.clipped_samples);
  if (r.self_test) {
    // Eq. 1.14: each asserted pin is the rate ST/S0 at the input.
    std::string pins;
    for (const auto& [name, rate] : {std::pair{"ST1", r.self_test->rates.st1_dps}, std::pair{"ST2", r.self_test->rates.st2_dps}})
      if (rate) pins += fmt::format("{}{} {:+.6g} deg/s", pins.empty() ? "" : ", ", name, *rate);
    text += fmt::format("self-test: {} equivalent input ({} column, Eq. 1.14), asserted in {} samples\n", pins,
                        to_string(r.self_test->rates.column), r.self_test->samples);
  }
  if (!r.groups.empty()) {
    text += fmt::format("{:>6} {:>12} {:>8} {:>16}\n", "group", "rate_dps", "count", "mean_output_v");
    for (const ReadingGroup& g : r.groups)
      text += fmt::format("{:>6} {:>12.6g} {:>8} {:>16.9f}\n", g.group, g.rate_dps, g.count, g.mean_output_v);
  }
  for (const std::string& w : r.warnings) text += "warning: " + w + "\n";
  print(text);
}

}  // namespace

void setup_simulate(CLI::App& app) {
  auto opt = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand("simulate", "Time simulation of the chain driven by a rate profile");
  sub->add_option("design", opt->design, "Design file (JSON)")->required();
  add_set_option(sub, opt->sets);
  sub->add_option("--profile", opt->profile, "Profile file (JSON, designs/profiles/README.md)");
  sub->add_option("--constant", opt->constant, "Quick profile: constant rate DPS (deg/s)");
  sub->add_option("--step", opt->step, "Quick profile: step 0 -> DPS at t = 0 (deg/s)");
  sub->add_option("--ramp", opt->ramp, "Quick profile: ramp from 0 at DPS_PER_S (deg/s per s)");
  sub->add_option("--sine", opt->sine, "Quick profile: sine AMP_DPS:FREQ_HZ");
  sub->add_option("--duration", opt->duration, "Length of a quick profile (s, default 10)");
  sub->add_option("--fs", opt->fs, "Sample rate (Hz; default the ADC's rate, else 1000)");
  sub->add_option("--seed", opt->seed, "Seed of the random generator")->capture_default_str();
  sub->add_option("--method", opt->method, "Integrator: exact or odeint")->capture_default_str();
  sub->add_option("--self-test-column", opt->self_test_column,
                  "Column of the part's self-test figures a profile's self_test segments assert: min, typ or max")
      ->capture_default_str();
  sub->add_flag("--no-noise", opt->no_noise, "Turn off every random term");
  sub->add_option("--off", opt->off,
                  "Turn off effects (comma list): white_noise, bias_instability, rate_random_walk, temperature, "
                  "nonlinearity, clipping, adc, table_jitter, photogate")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub->add_option("--out", opt->out, "Trace CSV: time_s,rate_true_dps,rate_ref_dps,output_v[,adc_code][,temperature_c[,temp_v]][,self_test] (- for stdout)");
  sub->add_option("--format", opt->format,
                  "Format of --out: csv (the trace), euroc (data.csv) or kalibr (imu0.csv): three gyro axes in rad/s "
                  "from runs with seeds SEED, SEED+1, SEED+2, time stamps in ns")
      ->capture_default_str();
  output_option(sub->add_option("--readings", opt->readings, "Readings CSV: group,rate_ref_dps,output_v,time_s,clipped"));
  sub->add_flag("--json", opt->json, "Print the summary as JSON");
  sub->callback([opt] { run_simulate(*opt); });
}

}  // namespace gyrochain::cli
