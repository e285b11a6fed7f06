// Tolerance analysis: seeded, multi-threaded Monte Carlo over the component and part spreads,
// and worst-case corners (docs/theory.md section 7).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gyrochain/design.hpp"
#include "gyrochain/designer.hpp"
#include "gyrochain/eseries.hpp"

namespace gyrochain {

class Chain;

/// The figures the tolerance analysis reports, in this order.
enum class ToleranceFigure { sensitivity, null, bandwidth, f_mid, range_min, range_max };
constexpr std::size_t tolerance_figure_count = 6;

/// JSON names of the figures, which also give their units: sensitivity_mv_per_dps (the
/// sensitivity figure is in mV/(deg/s), the unit of every sensitivity the commands print), null_v,
/// bandwidth_hz, f_mid_hz, range_min_dps, range_max_dps.
const std::array<const char*, tolerance_figure_count>& tolerance_figure_names();

/// Index of a figure from its name. @throws InputError (no context) listing the names; for the
/// old name sensitivity_v_per_dps, naming sensitivity_mv_per_dps.
std::size_t tolerance_figure_index(const std::string& name);

/// An acceptance window on one figure (units of the figure); either side may be infinite.
struct ToleranceSpec {
  std::size_t figure = 0;
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
};

/// Settings of a tolerance run.
struct ToleranceOptions {
  long long trials = 10000;   ///< Monte Carlo trials, 1 ... max_tolerance_trials
  std::uint64_t seed = 1;     ///< the same seed gives the same numbers on any thread count
  /// Worker threads; 0 = std::thread::hardware_concurrency() (1 where that is unknown). Where
  /// threads cannot be started, the calling thread runs every trial, with the same results.
  unsigned threads = 0;
  std::vector<ToleranceSpec> specs;
  bool force_netlist = false;  ///< use the netlist solver even where the closed form applies
  /// Return every trial's figures in ToleranceResult::values (for histograms).
  bool keep_values = false;
  /// One law for every varied quantity, in place of the design's "distributions" (CLI --dist).
  std::optional<Distribution> distribution;
  /// The "trimmed per board" scenario (Eq. 7.18): each trial's RNULL is chosen after its null
  /// without RNULL is measured at RATEOUT, to bring it back to the design's nominal null.
  bool trim_null = false;
  /// Series the trimmed RNULL is snapped to; none: the exact value.
  std::optional<ESeries> trim_series = ESeries::e96;
  /// Called with (trials done, trials in all) as the Monte Carlo advances, from the calling
  /// thread only, for a progress display; may be empty. It may throw to stop the run.
  std::function<void(long long, long long)> progress;
  /// >= 0: stop once more than this many trials fail (miss a spec, or `also_passes`), when only
  /// that decides (a yield certain to miss its target, Eq. 9.33); the result then says `stopped`
  /// and holds nothing else.
  long long stop_after_failures = -1;
  /// With stop_after_failures: a further test of a trial that meets every spec, from its
  /// deviations (tolerance_deviations, in ToleranceResult::parameters order) and its figures
  /// (tolerance_figure_names order); false counts it as failing. Called from any worker thread.
  std::function<bool(const double* deviations, const double* figures)> also_passes;
};

/// Largest accepted trial count. A run keeps every trial's six figures for the percentiles
/// (48 bytes a trial, 480 MB at this count).
constexpr long long max_tolerance_trials = 10'000'000;

/// One varied quantity: nominal +/- half_width (relative, or volts for the null), uniform within
/// it or normal with half_width = k_sigma standard deviations (Eq. 7.12, 7.16).
struct ToleranceParameter {
  std::string name;         ///< "S0", "VNULL0", "RSEN1", ..., or the stage element's name
  double nominal = 0.0;     ///< SI value
  double half_width = 0.0;  ///< relative half-width, or V for VNULL0
  bool absolute = false;    ///< half_width in volts (VNULL0)
  Distribution distribution;  ///< from the design's "distributions" or ToleranceOptions::distribution
};

/// The law of the named quantity in a design: its own entry in design.distributions, else the
/// "*" entry, else uniform. `name` is matched case-insensitively.
Distribution parameter_distribution(const Design& design, const std::string& name);

/// Standard deviation of a quantity's relative (or, for VNULL0, absolute) deviation, in units of
/// its half_width: 1/sqrt(3) for uniform, 1/k_sigma for normal (Eq. 7.16).
double deviation_sigma(const Distribution& distribution);

/// Statistics of one figure over the trials, and its worst-case corners.
struct FigureStatistics {
  double nominal = 0.0, mean = 0.0, std = 0.0;     ///< std: sample standard deviation (n - 1)
  double p01 = 0.0, p50 = 0.0, p99 = 0.0;          ///< percentiles, linear between order statistics
  double min = 0.0, max = 0.0;                      ///< over the trials
  double worst_low = 0.0, worst_high = 0.0;         ///< over the corners (Eq. 7.14)
};

/// One varied quantity's share of each figure's spread (Eq. 7.17).
struct ToleranceContribution {
  std::string parameter;  ///< ToleranceParameter::name
  /// (F(x_i = +s_i) - F(x_i = -s_i)) / 2 with every other quantity at nominal, s_i the deviation's
  /// standard deviation (deviation_sigma): the figure's standard deviation from this quantity
  /// alone, to first order, signed (positive when the figure rises with the quantity). Figure units.
  std::array<double, tolerance_figure_count> sigma{};
  /// 100 sigma_i^2 / sum_j sigma_j^2: the share of the linear variance (0 where that is 0).
  std::array<double, tolerance_figure_count> share_percent{};
};

/// The path a tolerance run takes: the datasheet's closed form, or the netlist's state space.
enum class TolerancePath { closed_form, netlist };
/// "closed_form" or "netlist" (tolerance --json's "method").
const char* to_string(TolerancePath path);

/// How a run's quantities are distributed over their tolerances: all uniform, all normal, or both.
enum class TrialDistribution { uniform, normal, mixed };
/// "uniform", "normal" or "mixed" (tolerance --json's "distribution").
const char* to_string(TrialDistribution distribution);

/// How the worst-case corners were found (Eq. 7.14): every one of the 2^k, or each figure's
/// extremes from its linear slopes.
enum class CornerMethod { all_corners, per_figure_extremes };
/// "all_corners" or "per_figure_extremes" (tolerance --json's "corner_method").
const char* to_string(CornerMethod method);

/// A trimmed RNULL's series by name: "E96", ..., or "exact" for none (tolerance's text and
/// --json's trim_null.series).
const char* trim_series_name(const std::optional<ESeries>& series);

/// Result of run_tolerance.
struct ToleranceResult {
  long long trials = 0;
  std::uint64_t seed = 0;
  unsigned threads = 0;
  TolerancePath method = TolerancePath::closed_form;
  CornerMethod corner_method = CornerMethod::all_corners;
  TrialDistribution distribution = TrialDistribution::uniform;
  long long corners = 0;      ///< corner evaluations made
  std::vector<ToleranceParameter> parameters;
  std::array<FigureStatistics, tolerance_figure_count> figures;
  std::optional<double> yield_percent;  ///< all specs met; none without specs
  std::vector<double> spec_yield_percent;  ///< per spec, in the order given
  /// More than options.stop_after_failures trials missed a spec: the run stopped there, and no
  /// figure, corner or contribution was computed.
  bool stopped = false;
  /// Each varied quantity's contribution to each figure's spread, in `parameters` order (Eq. 7.17).
  std::vector<ToleranceContribution> contributions;
  /// With trim_null: the null at RATEOUT every board is trimmed to (V), the design's nominal one.
  std::optional<double> trim_target_null_v;
  std::optional<ESeries> trim_series;  ///< with trim_null: the trimmed RNULL's series; none: exact (trim_series_name)
  /// sqrt(sum_i sigma_i^2) per figure: the linear estimate of the spread, beside the trials' std.
  std::array<double, tolerance_figure_count> linear_std{};
  /// Each figure's value in every trial, in trial order; empty unless options.keep_values.
  std::array<std::vector<double>, tolerance_figure_count> values;
  std::vector<std::string> warnings;
};

/// The quantities a design's tolerance run varies (tolerance > 0 only): S0, VNULL0, RSEN1,
/// RSEN2, ROUT, CMID, COUT, REXT, RNULL, then stage R, C, V and I elements; each with its law
/// (`distribution`, when given, for all).
std::vector<ToleranceParameter> tolerance_parameters(const Design& design,
                                                     const std::optional<Distribution>& distribution = std::nullopt);

/// The RNULL a board is trimmed with (Eq. 7.18): the null shift target_null_v - measured_null_v
/// at RATEOUT through Eq. 7.6 with the design's nominal ROUT', snapped to `series` (none: exact).
/// No RNULL (nullopt in rnull_ohm) when the shift is below 1 uV.
NullTrim trim_rnull(const Design& design, double measured_null_v, double target_null_v,
                    const std::optional<ESeries>& series);

/// Trial t's deviations x_i (in units of each half_width) for the given quantities: a uniform
/// quantity takes u_i in [-1, 1); a normal one z_i / k_sigma, z_i standard normal by Box-Muller
/// from u_i and a second draw u_{k+i} of the same stream (Eq. 7.12, 7.16). The same (seed, t)
/// gives the same x on every thread and platform.
std::vector<double> tolerance_deviations(const std::vector<ToleranceParameter>& parameters, std::uint64_t seed,
                                         long long trial);

/// The six figures of the design with each parameter at nominal + x_i * half_width (x_i in
/// [-1, 1], one per tolerance_parameters entry), through the closed form (designs without
/// stages, output at rateout) or the netlist solver.
/// @throws InputError if x has the wrong size; NumericalError from the solver.
std::array<double, tolerance_figure_count> tolerance_figures(const Chain& chain, const std::vector<double>& x,
                                                             bool force_netlist = false);

/// The contribution with the largest share of figure's linear variance (Eq. 7.17); the first of
/// equals, in `parameters` order.
/// @throws InputError("contributions", ...) when the result has none.
const ToleranceContribution& largest_contribution(const ToleranceResult& result, ToleranceFigure figure);

/// Seeded Monte Carlo (uniform or normal draws, Eq. 7.12-7.13, 7.16) and worst-case corners of a design.
/// @throws InputError naming "trials" for trials outside [1, max_tolerance_trials], or for a
///         spec with lo > hi;
///         NumericalError when a trial's circuit cannot be solved.
ToleranceResult run_tolerance(const Chain& chain, const ToleranceOptions& options);

}  // namespace gyrochain
