// Internal: the exact FOH recurrence of the chain (Eq. 4.3), the one kernel of the exact path.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "gyrochain/statespace.hpp"

namespace gyrochain::detail {

/// Exact discretization of x' = A x + B [1, r(t)] over one sample h for an input r that is
/// linear between samples (Eq. 4.3): x[k+1] = phi x[k] + gamma0 + gamma1 r[k] + gamma2 r[k+1].
struct FohDiscretization {
  Eigen::MatrixXd phi;
  Eigen::VectorXd gamma0, gamma1, gamma2;
};

/// The FOH discretization for sample interval h_s (s), from the matrix exponential of the
/// augmented system (Eq. 4.3). @throws NumericalError if the exponential is not finite.
FohDiscretization discretize_foh(const StateSpace& ss, double h_s);

/// DC steady state x = -A^-1 (b0 + b1 r) for the rate r (deg/s), the start of a run (Eq. 4.3).
/// @throws NumericalError when A is singular.
Eigen::VectorXd steady_state(const StateSpace& ss, double rate_dps);

/// The exact recurrence x[k+1] = phi x[k] + gamma0 + gamma1 r[k] + gamma2 r[k+1],
/// y[k] = C x[k] + D [1, r[k]] (Eq. 4.3), run over consecutive pieces of the input: the run starts
/// at the DC steady state of the first input.
class FohRecurrence {
 public:
  /// The recurrence of `ss` at sample_rate_hz (Hz).
  /// @throws NumericalError when the matrix exponential is not finite.
  FohRecurrence(const StateSpace& ss, double sample_rate_hz);
  /// Outputs 0 .. outputs-1 (outputs <= the state space's) of the next m samples, whose inputs are
  /// r[0 .. m): output o of sample i goes to y[i * outputs + o].
  /// @throws NumericalError on the first call when A is singular (no steady state).
  void run(const double* r, std::size_t m, std::size_t outputs, double* y);

 private:
  StateSpace ss_;
  std::size_t n_;
  std::vector<double> phi_, c_, g0_, g1_, g2_, d0_, d1_, x_, xn_;  // row-major copies
  double r_prev_ = 0.0;
  bool started_ = false;
};

/// All outputs (rows) of `ss` at each sample (columns) for the inputs r (deg/s) at sample_rate_hz.
/// @throws NumericalError as FohRecurrence does.
Eigen::MatrixXd simulate_exact(const StateSpace& ss, const std::vector<double>& rate_dps, double sample_rate_hz);

}  // namespace gyrochain::detail
