// Transfer functions of the chain: the closed-form datasheet path and the netlist path.
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "gyrochain/design.hpp"
#include "gyrochain/statespace.hpp"

namespace gyrochain {

/// The datasheet formulas for the chain without stages (docs/theory.md section 1).
struct ClosedForm {
  double rout_eff_ohm = 0.0;           ///< ROUT' = ROUT || REXT (Eq. 1.2)
  double sensitivity_v_per_dps = 0.0;  ///< S = S0 ROUT'/ROUT (Eq. 1.3)
  double null_v = 0.0;                 ///< null with REXT and RNULL (Eq. 1.4, paper Eq. 2)
  double f_mid_hz = 0.0;               ///< 1/(2 pi (RSEN1||RSEN2) CMID) (Eq. 1.5)
  double f_out_hz = 0.0;               ///< 1/(2 pi ROUT' COUT) (Eq. 1.6, paper Eq. 1)
  double bandwidth_hz = 0.0;           ///< -3 dB of the two real poles (Eq. 1.7)
  double enbw_hz = 0.0;                ///< noise bandwidth of the two poles (Eq. 1.8)
  double range_min_dps = 0.0;          ///< (output_min - null)/S (Eq. 1.9)
  double range_max_dps = 0.0;          ///< (output_max - null)/S (Eq. 1.9)
};

/// Closed-form figures of a design; stages are ignored (the caller checks they are absent).
ClosedForm closed_form(const Design& design);

/// Response of one output of a state-space model to the rate input.
class Transfer {
 public:
  /// Transfer from u[1] (rate, deg/s) to output `output` of `ss`.
  /// @throws InputError if the output index is out of range.
  explicit Transfer(StateSpace ss, Eigen::Index output = 0);

  /// Complex gain at f_hz (V per deg/s).
  std::complex<double> response(double f_hz) const;
  /// Gain and its derivative d/ds at s = j 2 pi f_hz.
  void response_and_derivative(double f_hz, std::complex<double>& h, std::complex<double>& dh) const;
  /// DC gain (V per deg/s) = sensitivity.
  double dc_gain() const;
  /// Poles (rad/s), eigenvalues of A.
  std::vector<std::complex<double>> poles() const;
  /// Pole magnitudes |p|/(2 pi) (Hz), ascending.
  std::vector<double> pole_magnitudes_hz() const;
  /// Upper -3 dB frequency relative to the DC gain (relative to the peak for a band-pass).
  /// @throws NumericalError if no crossing is found.
  double bandwidth_hz() const;
  /// Group delay at f_hz (s): -d(phase)/d(omega).
  double group_delay_s(double f_hz) const;
  /// Equivalent noise bandwidth: integral over f of |H(f)/H(0)|^2 (Hz), from the Lyapunov
  /// equation; nullopt when the response does not roll off (D != 0) or has no DC gain.
  std::optional<double> noise_bandwidth_hz() const;
  const StateSpace& state_space() const { return ss_; }

 private:
  StateSpace ss_;
  Eigen::Index out_;
  // Modal form H(s) = D + sum r_i/(s - p_i), used when A's eigenvectors are well conditioned
  // (Eq. 2.9); otherwise each evaluation solves (sI - A) x = B directly.
  bool modal_ = false;
  std::vector<std::complex<double>> modal_poles_, modal_residues_;
};

/// One point of a frequency sweep.
struct ResponsePoint {
  double frequency_hz;
  double gain_v_per_dps;  ///< |H|
  double magnitude_db;    ///< 20 log10 |H| (H in V/(deg/s))
  double phase_deg;       ///< unwrapped along the sweep
  double group_delay_s;
};

/// Log-spaced sweep of `points` frequencies from from_hz to to_hz (both included).
/// @throws InputError for points < 1, non-positive or reversed limits.
std::vector<ResponsePoint> sweep(const Transfer& tf, double from_hz, double to_hz, long points);

/// Receives consecutive points of a streamed sweep: `count` points starting at `points`.
using SweepSink = void (*)(void* context, const ResponsePoint* points, std::size_t count);

/// The same sweep, computed on one thread in blocks of at most `block` points and handed to
/// sink(context, ...) in order, in O(block) memory: a long sweep written to a file never holds
/// all its points. Frequencies, gains and group delays equal sweep()'s; the phase is unwrapped
/// sequentially (sweep() joins its threads' chunks by whole turns, which can differ from this
/// in the last bit when a turn is crossed).
/// @throws InputError as sweep() does; whatever the sink throws.
void sweep_blocks(const Transfer& tf, double from_hz, double to_hz, long points, SweepSink sink, void* context,
                  std::size_t block = 1024);

/// Everything `gyrochain info` reports about a design.
struct ChainSummary {
  double sensitivity_v_per_dps = 0.0;
  double null_v = 0.0;
  double rout_eff_ohm = 0.0;
  double f_mid_hz = 0.0;
  double f_out_hz = 0.0;
  double bandwidth_hz = 0.0;
  std::vector<double> poles_hz;
  double range_min_dps = 0.0;
  double range_max_dps = 0.0;
  std::optional<double> noise_bandwidth_hz;
  std::optional<double> noise_rms_dps;
  std::vector<std::string> warnings;
};

/// The chain's state space with the design's output node as output 0 (and rateout as output 1).
StateSpace chain_state_space(const Design& design);

/// Summary of a design through the netlist solver (closed-form pole figures for f_mid/f_out).
ChainSummary summarize(const Design& design);

}  // namespace gyrochain
