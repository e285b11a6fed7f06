// Design calculators: COUT for a bandwidth, RNULL for a null or an asymmetric range, and the
// effect of a range change (REXT) on the chain and on its calibration (docs/theory.md section 7).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "gyrochain/calibration_file.hpp"
#include "gyrochain/chain_range.hpp"
#include "gyrochain/design.hpp"
#include "gyrochain/eseries.hpp"
#include "gyrochain/self_test.hpp"

namespace gyrochain {

class Chain;

/// The chain's -3 dB bandwidth at the design's output node (Hz), through the netlist solver,
/// with COUT replaced by cout_f (F); cout_f = 0 removes COUT (the limit COUT -> 0).
/// @throws NumericalError when the response does not roll off or the circuit is singular.
double chain_bandwidth_hz(const Design& design, double cout_f);

/// The COUT (F) that gives the chain the -3 dB bandwidth target_hz (Eq. 7.3): the one COUT solver,
/// used by design_cout and by the synthesis's filter search. nullopt when no COUT reaches the
/// target (at or above the limit with COUT removed, Eq. 7.4) or the circuit cannot be solved.
/// The solve stops once |ln f3 - ln target_hz| < ln_tol: the default solves to the last digits
/// (design_cout's printed COUT); the synthesis's filter search, which only compares cutoffs,
/// asks 1e-4 (a full solve there made `design` 30 % slower, scripts/bench).
std::optional<double> solve_cout(const Design& design, double target_hz, double ln_tol = 1e-14);

/// Where a preferred value lies beside the exact one.
enum class CoutSide { below, above, exact };

/// "below", "above" or "exact" (the JSON's and the table's names).
const char* to_string(CoutSide side);

/// One preferred-value COUT and what it gives.
struct CoutCandidate {
  ESeries series = ESeries::e12;        ///< the series of the part
  CoutSide side = CoutSide::exact;      ///< below or above the exact value (exact if it is in the series)
  double cout_f = 0.0;                  ///< part value (F)
  double bandwidth_hz = 0.0;            ///< chain -3 dB with this part (Hz)
  double error_percent = 0.0;           ///< (bandwidth - target)/target * 100
  std::optional<double> noise_rms_dps;  ///< n sqrt(ENBW) with this part (deg/s rms, Eq. 1.10)
};

/// Result of design_cout.
struct CoutDesign {
  double target_bandwidth_hz = 0.0;
  double cout_exact_f = 0.0;      ///< COUT that puts the chain's -3 dB at the target (F, Eq. 7.3)
  double f_mid_hz = 0.0;          ///< CMID pole (Hz, Eq. 1.5)
  double max_bandwidth_hz = 0.0;  ///< chain -3 dB with COUT removed (Hz, Eq. 7.4)
  std::vector<CoutCandidate> candidates;  ///< below/above in `series`, then E6, E12, E24
  std::vector<std::string> warnings;
};

/// Solve for the COUT that gives the chain (REXT and stages included) the target -3 dB
/// bandwidth (Hz), and list the nearest parts of `series` and of E6, E12, E24.
/// @throws InputError when the target is not positive and finite, or cannot be reached (at or
///         above max_bandwidth_hz); the message names the largest CMID that would allow it, or
///         says the stages limit it.
/// @throws NumericalError from the netlist solver.
CoutDesign design_cout(const Design& design, double target_bandwidth_hz, ESeries series = ESeries::e12);

/// An RNULL and its rail that shifts the null by a given amount.
struct NullTrim {
  std::optional<double> rnull_ohm;  ///< none when no shift is needed
  NullRail rail = NullRail::gnd;
};

/// RNULL for a null shift delta_v (V) with the effective feedback resistance rout_eff_ohm
/// (ohm): Eq. 7.6 (paper Eq. 2 for ROUT' = 180 kOhm, VS = 5 V). |delta_v| < 1 uV needs none.
NullTrim rnull_for_shift(const Part& part, double rout_eff_ohm, double delta_v);

/// What design_rnull is asked: a range to centre or a null to reach.
struct RnullRequest {
  std::optional<double> range_min_dps;    ///< with range_max_dps: the range to centre (deg/s)
  std::optional<double> range_max_dps;
  std::optional<double> null_target_v;    ///< or: the wanted null (V)
  std::optional<double> null_measured_v;  ///< measured null of the board as built (V)
  double margin_v = 0.0;                  ///< output limits pulled in by this much (V)
  bool force = false;  ///< design a range past the part's limits (Eq. 1.11, rate_limit_dps) anyway, and
                       ///< past its rated range with no REXT for the rating (then it does not fit)
};

/// Result of design_rnull. Null and range figures are at RATEOUT with the E96 part fitted.
struct RnullDesign {
  double null_unadjusted_v = 0.0;  ///< null without RNULL (with the final REXT) (V)
  double null_target_v = 0.0;      ///< wanted null (V, Eq. 7.5 for a range)
  std::optional<double> rnull_exact_ohm;
  std::optional<NullRail> rnull_to;
  std::optional<double> rnull_e96_ohm;
  double null_result_v = 0.0;
  double range_min_dps = 0.0;
  double range_max_dps = 0.0;
  bool fits = false;  ///< the range (or the null) lies within the limits pulled in by the margin and,
                      ///< for a range, within the part's rated range x ROUT/ROUT' (Eq. 1.16)
  std::string binding;  ///< when it does not fit: the limit that fails ("the part's rated range ...")
  std::optional<double> rext_needed_ohm;  ///< E96 REXT when the span needs a range extension
  double rout_eff_ohm = 0.0;              ///< ROUT' in the result (ohm)
  double sensitivity_v_per_dps = 0.0;     ///< at RATEOUT in the result
  RatedRange rated;                       ///< the part's rated range at ROUT' beside the range at RATEOUT (Eq. 1.16)
  std::vector<std::string> warnings;      ///< with the rated-range warning when a range asked for reaches past it
};

/// Size RNULL (and REXT when the span does not fit) for a range or a null target.
/// @throws InputError for an empty or reversed range, both or neither of range and target,
///         a target outside the output limits, or a margin that leaves no room; and, unless
///         request.force, InputError("range_dps", ...) for a range that needs ROUT' below the
///         part's limit ROUT/4 (Eq. 1.11) or reaches beyond its rate_limit_dps, naming the
///         widest range that is possible. Without force no REXT below that limit is fitted;
///         with it, InputError("range_dps", ...) for a range whose span needs a REXT below the
///         smallest resistance a design file takes (1 mohm, design_limits.hpp), naming the widest
///         range that can be built. A range past the part's rated range (Eq. 1.16) is a warning naming both.
RnullDesign design_rnull(const Design& design, const RnullRequest& request);

/// What design_range is asked.
struct RangeRequest {
  std::optional<double> rext_ohm;       ///< the REXT to fit (ohm), or
  std::optional<double> full_scale_dps; ///< the wanted full scale (deg/s), which gives REXT
  ESeries series = ESeries::e96;        ///< series for the REXT from full_scale_dps
  double rext_tolerance = 0.01;         ///< relative tolerance of the new REXT
  std::optional<CalibrationSummary> calibration;  ///< measured calibration to scale
  bool force = false;  ///< fit a REXT past the part's limits (Eq. 1.11, rate_limit_dps) anyway
};

/// What the predicted calibration scales: the design's own figures or a measured calibration.
enum class CalibrationSource { design, calibration };

/// "design" or "calibration" (the JSON's and the text's names).
const char* to_string(CalibrationSource source);

/// The calibration predicted after the range change (Eqs. 7.9-7.11).
struct PredictedCalibration {
  CalibrationSource source = CalibrationSource::design;  ///< the calibration file's figures, or the design's
  double sensitivity_mv_per_dps = 0.0;  ///< k'
  double slope_dps_per_v = 0.0;         ///< a'
  double intercept_dps = 0.0;           ///< b'
  double null_v = 0.0;                  ///< after the RNULL re-trim (V)
  double null_untrimmed_v = 0.0;        ///< with the old RNULL left in place (V)
  double sensitivity_low_mv_per_dps = 0.0;  ///< band over ROUT and REXT tolerance corners
  double sensitivity_high_mv_per_dps = 0.0;
  double slope_low_dps_per_v = 0.0;
  double slope_high_dps_per_v = 0.0;
  std::optional<double> slope_stderr_dps_per_v;  ///< the fit's standard error, scaled
};

/// Result of design_range.
struct RangeDesign {
  double rext_ohm = 0.0;
  std::optional<double> rext_exact_ohm;  ///< exact REXT for full_scale_dps
  double rout_eff_ohm = 0.0;
  double range_multiplier = 0.0;  ///< ROUT'_old / ROUT'_new
  double sensitivity_v_per_dps = 0.0;
  double range_min_dps = 0.0;  ///< with the design's RNULL left as it is
  double range_max_dps = 0.0;
  double range_retrimmed_min_dps = 0.0;  ///< with the null re-trimmed to where it was
  double range_retrimmed_max_dps = 0.0;
  double f_out_hz = 0.0;
  double bandwidth_hz = 0.0;
  std::optional<double> noise_rms_dps;
  double cout_restore_f = 0.0;      ///< COUT that gives back the design's bandwidth (F)
  double cout_restore_e12_f = 0.0;  ///< nearest E12 part
  double cout_restore_e12_bandwidth_hz = 0.0;
  double null_v = 0.0;  ///< with the design's RNULL left as it is (V)
  std::optional<double> rnull_retrim_ohm;
  std::optional<NullRail> rnull_retrim_to;
  std::optional<double> rnull_retrim_e96_ohm;
  PredictedCalibration predicted;
  RatedRange rated;  ///< the part's rated range at the new ROUT' beside the chain's range (Eq. 1.16)
  std::optional<SelfTestShift> self_test;  ///< ST1/ST2 shift at the output node after the change (Eq. 1.14)
  std::vector<std::string> warnings;  ///< with the rated-range warning when a full scale asked for reaches past it
};

/// The chain after fitting a REXT (replacing any REXT of the design). With a calibration, the
/// board is the calibrated one: the part's V_NULL0 is moved so that the output node's null is
/// the measured null, and every null, range and re-trim figure starts from it.
/// @throws InputError for a non-positive REXT or full scale, a full scale the design already
///         reaches, or a calibration whose figures are not positive; and, unless request.force,
///         InputError("rext_ohm", ...) for a REXT that puts ROUT' below ROUT/4 (Eq. 1.11) or
///         InputError("full_scale_dps", ...) for a full scale that needs it or is beyond the
///         part's rate_limit_dps, naming the smallest REXT or the widest full scale possible;
///         with it, the same for a REXT below 1 mohm, the smallest resistance a design file takes
///         (design_limits.hpp), or a full scale that needs one, naming the widest full scale.
///         A full scale past the part's rated range (Eq. 1.16) is a warning naming both.
RangeDesign design_range(const Chain& chain, const RangeRequest& request);

/// The design with the COUT of design_cout's answer `r`: the `series` candidate whose bandwidth
/// is nearest the target (the file's COUT tolerance kept). @throws InputError("series", ...) when
/// `r` has no candidate of `series`.
Design apply_cout(const Design& design, const CoutDesign& r, ESeries series);

/// The design with design_rnull's answer: the E96 RNULL on its rail (none when none is needed)
/// and the E96 REXT when the range needed one (tolerances kept from the design, else 1 %).
Design apply_rnull(const Design& design, const RnullDesign& r);

/// The design after design_range's change: the new REXT (with `rext_tolerance`), the E12 COUT that
/// restores the bandwidth, and the E96 RNULL re-trim on its rail (no RNULL when none is needed).
Design apply_range(const Design& design, const RangeDesign& r, double rext_tolerance);

}  // namespace gyrochain
