// `gyrochain calibrate READINGS.csv`: the paper's calibration processing and IEEE figures.
#include <functional>
#include <cmath>
#include <memory>
#include <optional>

#include <fmt/core.h>

#include "commands.hpp"
#include "common.hpp"
#include "json_out.hpp"
#include "progress.hpp"
#include "calibration_file_json.hpp"
#include "flag_names.hpp"
#include "present/imu_calibration.hpp"
#include "present/requests.hpp"
#include "gyrochain/calibrate.hpp"
#include "gyrochain/calibration_file.hpp"
#include "gyrochain/chain.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/rate_conversion.hpp"
#include "gyrochain/imu_log.hpp"
#include "gyrochain/rate_log.hpp"
#include "gyrochain/step.hpp"
#include "gyrochain/temp_calibration.hpp"
#include "gyrochain/transfer.hpp"
#include "gyrochain/units.hpp"

namespace gyrochain::cli {

using namespace gyrochain::present;  // the presentation layer's builders (json_out.hpp)

namespace {

struct CalibrateOptions {
  std::string readings;
  std::string design;
  std::vector<std::string> sets;  // --set NAME=VALUE
  std::string null_text;
  std::string rate_column = "rate_ref_dps";
  std::string voltage_column = "output_v";
  bool codes = false;  // --codes: the voltage column holds codes of the design's ADC
  bool json = false;
  std::string out;
  // --log: the input is a continuous rate-table log, cut into readings here (Eq. 5.15).
  bool log = false;
  std::string time_column = "time_s";
  std::string settle_text, interval_text = "30", window_text = "0", tolerance_text = "0.05";
  // Temperature (Eqs. 5.16-5.18): a deg C column or the part's TEMP output in volts.
  std::string temperature_column, temp_volts_column, temp_model = "linear";
  // --rates (with --axis, --block): an EuRoC or Kalibr log cut by the table's schedule (Eq. 5.19).
  std::string rates, axis, block_text = "1";
  std::vector<std::string> flags_given;  // the flags on the command line that an IMU log does not take
};

std::string opt_text(const std::optional<double>& v, const char* fmtspec) {
  return v ? fmt::format(fmt::runtime(fmtspec), *v) : std::string("-");
}

std::string table(const Calibration& c, const std::string& origin) {
  std::string out;
  out += fmt::format("readings    {} used, {} rejected ({})\n", c.readings, c.rejected.size(), origin);
  out += fmt::format("null        {:.6f} V (from {}{})\n", c.null_v, to_string(c.null_source),
                     c.null_stderr_v ? fmt::format(", +/- {:.2g} V standard error", *c.null_stderr_v) : "");
  out += "groups (paper Table 1; V from the null, k = mean of 1000 V/omega)\n";
  out += fmt::format("  {:>12} {:>6} {:>12} {:>10} {:>14} {:>14}\n", "rate deg/s", "count", "mean V", "std V",
                     "k mV/(deg/s)", "omega = a V");
  for (const auto& g : c.groups)
    out += fmt::format("  {:>12.6g} {:>6} {:>12.6f} {:>10} {:>14} {:>14}\n", g.rate_dps, g.count, g.mean_v,
                       opt_text(g.std_v, "{:.2e}"), opt_text(g.sensitivity_mv_per_dps, "{:.4f}"),
                       g.slope_dps_per_v ? fmt::format("{:.3f} V", *g.slope_dps_per_v) : std::string("-"));
  out += fmt::format("mean k      {:.4f} mV/(deg/s)\n", c.mean_sensitivity_mv_per_dps);
  out += fmt::format("Eq. 3       omega = {:.3f} V            (1000/mean k)\n", c.mean_slope_dps_per_v);
  out += fmt::format("Eq. 4       omega = {:.3f} V {:+.4f}    (least squares, {} readings)\n", c.fit.slope,
                     c.fit.intercept, c.fit.n);
  if (c.fit.slope_ci95)
    out += fmt::format("            slope {:.4f} +/- {:.2g} (95 %: {:.4f} to {:.4f}); intercept {:+.4f} +/- {:.2g} deg/s\n",
                       c.fit.slope, *c.fit.slope_stderr, (*c.fit.slope_ci95)[0], (*c.fit.slope_ci95)[1],
                       c.fit.intercept, *c.fit.intercept_stderr);
  out += fmt::format("Eq. 5       R = {:.6f}, R^2 = {:.6f}; residual rms {:.4g} deg/s\n", c.fit.r, c.fit.r2,
                     c.fit.residual_rms);
  out += fmt::format("inverse     V = {:.6g} mV/(deg/s) * omega + {:.6f} V (absolute output at zero rate)\n",
                     c.inverse_fit.slope * 1e3, c.inverse_offset_abs_v);
  out += "largest errors (paper Fig. 6)\n";
  out += fmt::format("  own-group k  {:.3f} %  {:.4g} deg/s\n", c.group_max_percent, c.group_max_dps);
  out += fmt::format("  mean k       {:.3f} %  {:.4g} deg/s\n", c.mean_max_percent, c.mean_max_dps);
  out += fmt::format("  fitted line  {:.3f} %  {:.4g} deg/s\n", c.fit_max_percent, c.fit_max_dps);
  out += fmt::format("nonlinearity {:.4f} % FS (best-fit line, FS = {:.6g} deg/s)\n", c.nonlinearity_percent_fs,
                     c.full_scale_dps);
  out += c.asymmetry_percent
             ? fmt::format("asymmetry   {:.4f} % (S+ {:.6g}, S- {:.6g} mV/(deg/s))\n", *c.asymmetry_percent,
                           *c.sensitivity_pos_v_per_dps * 1e3, *c.sensitivity_neg_v_per_dps * 1e3)
             : std::string("asymmetry   - (the data hold one sign of rate only)\n");
  for (const auto& r : c.rejected)
    out += fmt::format("rejected    line {}: {:.6g} deg/s, {:.6f} V: {}\n", r.line, r.rate_ref_dps, r.output_v, r.reason);
  for (const auto& w : c.warnings) out += "warning: " + w + "\n";
  return out;
}

// The plateau table of a cut log: what was found, so the user can check the cut; with the mean
// temperature of each plateau's readings when the log has a temperature column.
std::string plateau_table(const LogCut& cut, const PlateauCutOptions& p) {
  const bool temp = !cut.plateaus.empty() && cut.plateaus.front().temperature_c;
  std::string out = fmt::format("log         {} plateaus, {} readings (settle {:.4g} s, a reading every {:.4g} s)\n",
                                cut.plateaus.size(), cut.readings.list.size(), p.settle_s, p.interval_s);
  out += fmt::format("  {:>5} {:>12} {:>10} {:>10} {:>8} {:>12} {:>10}{}\n", "group", "rate deg/s", "from s",
                     "to s", "readings", "mean V", "std V", temp ? fmt::format(" {:>8}", "mean C") : "");
  for (const LogPlateau& q : cut.plateaus)
    out += fmt::format("  {:>5} {:>12.6g} {:>10.6g} {:>10.6g} {:>8} {:>12.6f} {:>10.2e}{}\n", q.group, q.rate_dps,
                       q.start_s, q.end_s, q.readings, q.mean_v, q.std_v,
                       q.temperature_c ? fmt::format(" {:>8.2f}", *q.temperature_c) : "");
  for (const auto& w : cut.warnings) out += "warning: " + w + "\n";
  return out;
}

// Coefficient k of a temperature polynomial, in mV (or uV/(deg/s)) per K^k, with its interval.
std::string coefficient_text(const TempCoefficient& k, int power, double scale, const char* unit) {
  const std::string per = power == 0 ? "" : power == 1 ? "/K" : "/K^2";
  return fmt::format("{:.6g} {}{} +/- {:.2g} (95 %: {:.6g} to {:.6g})", k.value * scale, unit, per,
                     k.stderr_value * scale, k.ci95[0] * scale, k.ci95[1] * scale);
}

std::string temperature_table(const TempCalibration& t) {
  const bool q = t.model == TempModel::quadratic;
  std::string out = fmt::format("temperature {} model, {} readings, T {:.2f} to {:.2f} C, dT = T - {:g} C (Eq. 5.16)\n",
                                to_string(t.model), t.readings, t.temperature_min_c, t.temperature_max_c,
                                t.reference_c);
  out += q ? "  null(T) = a0 + a1 dT + a2 dT^2 (V);  S(T) = s0 + s1 dT + s2 dT^2 (V/(deg/s))\n"
           : "  null(T) = a0 + a1 dT (V);  S(T) = s0 + s1 dT (V/(deg/s))\n";
  out += "  rate = (V - null(T)) / S(T)   (Eq. 5.18)\n";
  for (std::size_t k = 0; k < t.null_v.size(); ++k)
    out += fmt::format("  a{}  {}\n", k, coefficient_text(t.null_v[k], static_cast<int>(k), 1e3, "mV"));
  for (std::size_t k = 0; k < t.sensitivity_v_per_dps.size(); ++k)
    out += fmt::format("  s{}  {}\n", k,
                       coefficient_text(t.sensitivity_v_per_dps[k], static_cast<int>(k), 1e3, "mV/(deg/s)"));
  out += fmt::format("  residual rms {:.4g} mV ({:.4g} deg/s) before compensation, {:.4g} mV ({:.4g} deg/s) after\n",
                     t.residual_rms_before_v * 1e3, t.residual_rms_before_dps, t.residual_rms_after_v * 1e3,
                     t.residual_rms_after_dps);
  return out;
}

// The log's temperature columns and the conversion of a TEMP voltage (Eq. 1.15).
void set_temperature_columns(const CalibrateOptions& o, const std::optional<Design>& design, RateLogColumns& c) {
  if (!o.temperature_column.empty() && !o.temp_volts_column.empty())
    throw InputError("--temp-volts-column: give it or --temperature-column, not both");
  c.temperature_c = o.temperature_column;
  c.temp_v = o.temp_volts_column;
  if (o.temp_volts_column.empty()) return;
  if (!design) throw InputError("--temp-volts-column: needs --design D, whose part gives the TEMP output's figures");
  if (!design->part.temp_output)
    throw InputError("--temp-volts-column: the part " + design->part.model + " of " + o.design +
                     " has no temp_output figures to convert TEMP volts to deg C");
  c.temp_output = design->part.temp_output;
}

// The settling dropped at each plateau's start: --settle, else 5 x the design's 2 % settling
// time (Eq. 5.15).
double settle_of(const CalibrateOptions& o, const std::optional<Design>& design,
                 const std::function<const Chain&()>& chain) {
  if (!o.settle_text.empty()) return option_value("--settle", o.settle_text, Unit::second);
  if (!design) throw InputError("--settle: required with --log when no --design gives the chain's settling time");
  return default_log_settle_s(chain());
}

// --codes: the voltage column's ADC codes to volts through the design's ADC (Eq. 4.12), as allan
// --codes reads them; a code column without --codes is refused, never read as volts.
void check_codes(const CalibrateOptions& o, const std::optional<Design>& design) {
  if (!o.codes) {
    if (o.voltage_column.find("code") != std::string::npos)
      throw InputError("--voltage-column: \"" + o.voltage_column +
                       "\" holds ADC codes, not volts: add --codes (with --design D, whose ADC converts them)");
    return;
  }
  if (!design) throw InputError("--codes: needs --design D, whose ADC (simulation.adc) turns codes into volts");
  if (!design->simulation.adc)
    throw InputError("--codes: the design " + o.design + " has no ADC (simulation.adc), so its codes have no volts");
}

// A code of line `line` in volts, refused at the file, line and code column (a Location).
double code_volts(const CalibrateOptions& o, const Design& d, double code, std::size_t line) {
  return present::code_volts_at(*d.simulation.adc, code,
                                Location{.file = o.readings, .line = static_cast<long>(line), .column_name = o.voltage_column},
                                " (--codes, the ADC of " + o.design + ")");
}

// The units of an IMU log's calibration, said before its tables: what "V" holds there.
std::string imu_preface(const ImuCalibrationRun& r) {
  const ImuLogCut& l = r.log;
  return fmt::format("imu log     {} axis {} (\"{}\", {:.6g} Hz): its rad/s converted to deg/s; below, every V is "
                     "this output in deg/s, from 0 deg/s (the null of a rate), so a is (deg/s)/(deg/s) and b deg/s\n"
                     "plateaus    {} found in the output, one per given rate (blocks of {:g} s, block noise {:.3g} "
                     "deg/s, a transition steps by more than {:.3g} deg/s; each run's edge blocks dropped)\n",
                     to_string(l.format), to_string(l.axis), l.column, l.sample_rate_hz, l.plateaus.size(),
                     r.find.block_s, l.block_noise_dps, l.threshold_dps);
}

// calibrate --log --rates: an EuRoC or Kalibr log cut by the given schedule (Eq. 5.19).
void run_imu_calibrate(const CalibrateOptions& o) {
  if (!o.log)
    throw InputError("--rates: needs --log (the input is a continuous IMU log, cut by the rates into readings)");
  if (!o.flags_given.empty()) throw not_with_rates(o.flags_given.front());
  if (!o.out.empty())
    throw InputError("--out: a calibration file holds volts; an IMU log's calibration is in deg/s of output and is "
                     "printed (--json), not written as one");
  ImuCalibrationArgs args{o.rates, o.axis, o.block_text, o.settle_text.empty() ? "0" : o.settle_text,
                          o.interval_text, o.window_text, o.tolerance_text};
  const ImuCalibrationRun r =
      with_flag_names(cli_flags::imu_calibration, [&] { return run_imu_calibration(o.readings, args); });
  if (o.json) print_json(imu_calibration_json(r));
  else print(imu_preface(r) + plateau_table(r.log.cut, r.cut) + table(r.calibration, o.readings));
}

void run_calibrate(const CalibrateOptions& o) {
  const CsvReadProgressLine reading("calibrate");  // a big log's read, on a terminal only
  if (!o.rates.empty()) return run_imu_calibrate(o);
  if (!o.axis.empty()) throw InputError("--axis: needs --rates (the schedule of an EuRoC or Kalibr log)");
  CalibrationOptions opts;
  if (!o.null_text.empty()) opts.null_v = option_value("--null", o.null_text, Unit::volt);
  if (o.rate_column == o.voltage_column)
    throw InputError("--rate-column and --voltage-column name the same column \"" + o.rate_column + "\"");
  // Validate every input before any output is written.
  refuse_imu_log_calibration(o.readings);  // no reference rate in an EuRoC or Kalibr log
  std::optional<Design> design;
  if (!o.design.empty()) design = load_design_arg(o.design, o.sets);
  check_codes(o, design);
  std::optional<Chain> chain;  // the design's one chain, derived when first read
  auto chain_of = [&]() -> const Chain& {
    if (!chain) chain.emplace(make_chain(*design));
    return *chain;
  };
  Readings readings;
  std::optional<LogCut> cut;
  const bool with_temperature = !o.temperature_column.empty() || !o.temp_volts_column.empty();
  if (!o.temp_volts_column.empty() && !o.log)
    throw InputError("--temp-volts-column: needs --log (a readings CSV takes --temperature-column in deg C)");
  const TempModel temp_model =
      with_flag_names({{"temp_model", "--temp-model"}}, [&] { return parse_temp_model(o.temp_model); });
  PlateauCutOptions po;
  if (o.log) {
    po.settle_s = settle_of(o, design, chain_of);
    po.interval_s = option_value("--interval", o.interval_text, Unit::second);
    po.window_s = option_value("--window", o.window_text, Unit::second);
    po.rate_tolerance_dps = option_value("--rate-tolerance", o.tolerance_text, Unit::dps);
    RateLogColumns columns{o.time_column, o.rate_column, o.voltage_column, "", "", std::nullopt};
    set_temperature_columns(o, design, columns);
    RateLog log = read_rate_log(o.readings, columns);
    if (o.codes)
      for (std::size_t i = 0; i < log.output_v.size(); ++i)
        log.output_v[i] = code_volts(o, *design, log.output_v[i], log.line[i]);
    cut = with_flag_names({{"settle_s", "--settle"}, {"interval_s", "--interval"}, {"window_s", "--window"},
                           {"rate_tolerance_dps", "--rate-tolerance"}},
                          [&] { return cut_plateaus(log, po); });
    readings = cut->readings;
  } else {
    if (!o.temperature_column.empty() && (o.temperature_column == o.rate_column || o.temperature_column == o.voltage_column))
      throw InputError("--temperature-column: names the same column as --" +
                       std::string(o.temperature_column == o.rate_column ? "rate" : "voltage") + "-column, \"" +
                       o.temperature_column + "\"");
    try {
      readings = read_readings_csv(o.readings, {o.rate_column, o.voltage_column, o.temperature_column});
    } catch (const InputError& e) {
      if (e.parameter() != "readings") throw;
      throw InputError(e.detail() + ": cut it into readings with `gyrochain calibrate " + o.readings + " --log`");
    }
    if (o.codes)
      for (Reading& r : readings.list)
        r.output_v = code_volts(o, *design, r.output_v, r.line);
  }
  if (design) opts.design_null_v = chain_of().dc_output_at_rest()(0);
  const Calibration c = present::run_calibration(readings, opts, o.readings, cli_words::no_null_fix);
  std::optional<TemperatureSection> temperature;
  if (with_temperature)
    temperature = TemperatureSection{fit_temperature(readings, temp_model),
                                     o.temperature_column.empty() ? TemperatureColumn::temp_volts : TemperatureColumn::celsius,
                                     o.temperature_column.empty() ? o.temp_volts_column : o.temperature_column};
  if (!o.out.empty()) write_output(o.out, calibration_file_json(c, temperature));
  if (o.json) {
    if (o.out == "-") return;
    if (!cut) {
      print(calibration_file_json(c, temperature));
      return;
    }
    nlohmann::json j = detail::calibration_file_object(c, temperature);
    j["log"] = log_cut_json(*cut, po);
    print_json(j);
  } else if (o.out != "-") {
    print((cut ? plateau_table(*cut, po) : std::string()) + table(c, o.readings) +
          (temperature ? temperature_table(temperature->fit) : std::string()));
  }
}

}  // namespace

void setup_calibrate(CLI::App& app) {
  auto opt = std::make_shared<CalibrateOptions>();
  CLI::App* sub = app.add_subcommand(
      "calibrate", "Fit rate-table readings: Table 1 groups, Eq. 3-5, errors, nonlinearity, asymmetry");
  sub->add_option("readings", opt->readings,
                  "Readings CSV (header row; rate_ref_dps, output_v, optional group, clipped), or with --log a "
                  "continuous log (time_s, rate_ref_dps, output_v), or with --log --rates an EuRoC or Kalibr log")
      ->required();
  sub->add_flag("--log", opt->log, "The input is a continuous rate-table log: find its plateaus and cut readings");
  sub->add_option("--time-column", opt->time_column, "With --log: time column (s)")->capture_default_str();
  sub->add_option("--settle", opt->settle_text,
                  "With --log: seconds dropped at each plateau's start (default: 5 x the design's settling time; with "
                  "--rates, after the edge block, 0)");
  sub->add_option("--interval", opt->interval_text, "With --log: one reading every this many seconds")
      ->capture_default_str();
  sub->add_option("--window", opt->window_text, "With --log: each reading averages this long (s; 0 = the interval)")
      ->capture_default_str();
  sub->add_option("--rate-tolerance", opt->tolerance_text,
                  "With --log: a plateau's reference rate stays within this of its first sample (deg/s); with --rates, "
                  "the least step between block means that is a transition")
      ->capture_default_str();
  sub->add_option("--rates", opt->rates,
                  "With --log on an EuRoC or Kalibr log: the rate table's schedule in deg/s, in the order it ran "
                  "(\"-150,-100,...,150\"); the plateaus are found in the gyro's own output and given these rates");
  sub->add_option("--axis", opt->axis, "With --rates: the gyro axis the table turned (x, y or z)");
  sub->add_option("--block", opt->block_text,
                  "With --rates: the output is averaged over blocks this long (s) to find its plateaus")
      ->capture_default_str();
  sub->add_option("--temperature-column", opt->temperature_column,
                  "Sensor temperature column (deg C), of the readings or with --log of the log; fits null and "
                  "sensitivity against it");
  sub->add_option("--temp-volts-column", opt->temp_volts_column,
                  "With --log and --design: the part's TEMP output column (V), converted with its figures (Eq. 1.15)");
  sub->add_option("--temp-model", opt->temp_model, "Temperature model of null and sensitivity: linear or quadratic")
      ->capture_default_str();
  CLI::Option* design_opt = sub->add_option("--design", opt->design, "Design file whose null is used when no zero-rate readings exist");
  add_set_option(sub, opt->sets)->needs(design_opt);
  sub->add_option("--null", opt->null_text, "Null voltage (V) the outputs are measured from; overrides the rest");
  sub->add_option("--rate-column", opt->rate_column, "Reference rate column (deg/s)")->capture_default_str();
  sub->add_option("--voltage-column", opt->voltage_column, "Output voltage column (V)")->capture_default_str();
  sub->add_flag("--codes", opt->codes,
                "The voltage column holds codes of the design's ADC (needs --design), converted to volts as allan --codes");
  sub->add_flag("--json", opt->json, "Print one JSON object");
  sub->add_option("--out", opt->out, "Write the JSON object to this file (atomic)");
  sub->callback([opt, sub] {
    for (const char* f : {"--design", "--null", "--codes", "--temperature-column", "--temp-volts-column",
                          "--temp-model", "--rate-column", "--voltage-column", "--time-column"})
      if (sub->get_option(f)->count() > 0) opt->flags_given.emplace_back(f);
    run_calibrate(*opt);
  });
}

}  // namespace gyrochain::cli
