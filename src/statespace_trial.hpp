// A Monte Carlo trial's state space and DC outputs, reduced through G alone (docs/theory.md
// Eq. 3.11): the speed code of the tolerance analysis's netlist path (docs/performance.md).
// Internal, beside statespace_plan.hpp: it keeps the plan's structure and answers only for the
// values it can vouch for; anything else goes back to the full reduction of state_space().
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gyrochain/netlist.hpp"
#include "gyrochain/statespace.hpp"
#include "statespace_plan.hpp"

namespace gyrochain::detail {

/// A partial-pivot LU of diag(scale)·M for small dense M (statespace_trial.cpp).
class SmallLu {
 public:
  void compute(const Eigen::MatrixXd& m, const Eigen::VectorXd& scale);
  /// Every pivot above 1e-10 of the largest, and finite.
  bool pivots_clear() const;
  /// B := (diag(scale)·M)⁻¹ B; B's rows are to be scaled by the caller.
  void solve_in_place(Eigen::MatrixXd& b) const;

 private:
  Eigen::Index n_ = 0;
  Eigen::MatrixXd a_;
  std::vector<Eigen::Index> perm_;
};

/// Eq. 3.8 on the row-scaled LU of G (`lu` of diag(`scale`)·G): true when every op-amp's DC
/// loop gain is clearly below 1 (Sherman-Morrison on G's factors, one solve a loop, `y` its
/// work space). False is no verdict: the full reduction's own check (one full-pivot LU of G' a
/// loop) then decides.
bool dc_loops_clearly_stable(const Netlist& net, const std::vector<DcLoop>& loops, const SmallLu& lu,
                             const Eigen::VectorXd& scale, Eigen::MatrixXd& y);
/// The same from G itself: its row scaling and LU, then as above; false also when a pivot of G is
/// not clear (SmallLu::pivots_clear).
bool dc_loops_clearly_stable(const Netlist& net, const std::vector<DcLoop>& loops, const Eigen::MatrixXd& g);

/// The state space of Eq. 3.5 and the DC outputs of Eq. 2.6 of a netlist of one structure, for
/// each new set of values: one row-scaled partial-pivot LU of G (a few hundred flops at the
/// chain's size) instead of the full-pivot LU and inverse of M, and the DC outputs straight from
/// G x = B u instead of through A⁻¹ (Eq. 3.11).
class TrialSolver {
 public:
  /// The structure of `nominal`. The fast path is off (enabled() false) when the nominal drops a
  /// capacitor across a source (Eq. 3.4a), or is refused, or does not reduce this way.
  TrialSolver(const Netlist& nominal, const std::vector<std::string>& output_nodes);
  bool enabled() const { return enabled_; }
  /// A, B, C, D of `netlist` in `ss` (its states in state_space()'s order; names, outputs and
  /// no_dc_path are left as they are), and the outputs at DC for u = [1, 0] (`y0`) and u = [1, 1]
  /// (`y1`). False, with nothing promised, when the netlist has another structure, when a pivot
  /// of G or of the states' DC resistance falls below 1e-10 of the largest, when an op-amp's DC
  /// loop gain (Eq. 3.8) is not clearly below 1, or when a result is not finite: the caller then
  /// takes state_space(), which decides and names the fault.
  bool solve(const Netlist& netlist, StateSpace& ss, Eigen::VectorXd& y0, Eigen::VectorXd& y1);

 private:
  struct State {
    int p = -1, n = -1;       ///< MNA variables the state's voltage is taken across (-1 = gnd)
    std::size_t element = 0;  ///< its element (a capacitor's value is its capacitance)
    bool capacitor = true;    ///< else a pole state, whose C entry is 1/(2 pi GBW)
  };
  bool dc_loops_stable(const Netlist& netlist);

  MnaLayout layout_;
  std::vector<int> output_index_;
  std::vector<State> states_;
  std::vector<DcLoop> loops_;
  bool enabled_ = false;
  Eigen::MatrixXd g_, c_, b_, m_, rhs_, sol_;
  Eigen::MatrixXd y_;  ///< dc_loops_stable's solve, kept to spare an allocation a loop
  Eigen::VectorXd scale_, mscale_, cinv_;
  SmallLu lu_, mlu_;
};

}  // namespace gyrochain::detail
