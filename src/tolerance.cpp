// Tolerance analysis: seeded Monte Carlo on std::thread workers, order-independent statistics,
// worst-case corners; closed-form fast path and netlist path (docs/theory.md section 7).
#include "gyrochain/tolerance.hpp"

#include <algorithm>
#include <cstddef>
#include <atomic>
#include <cctype>
#include <cmath>
#include <complex>
#include <exception>
#include <limits>
#include <string>
#include <mutex>
#include <system_error>
#include <functional>
#include <thread>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <fmt/core.h>

#include "gyrochain/chain.hpp"
#include "gyrochain/chain_range.hpp"
#include "gyrochain/closed_form.hpp"
#include "gyrochain/circuit_error.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/netlist.hpp"
#include "gyrochain/noise.hpp"
#include "gyrochain/statespace.hpp"
#include "gyrochain/transfer.hpp"
#include "gyrochain/units.hpp"
#include "bandwidth_search.hpp"
#include "statespace_plan.hpp"
#include "statespace_trial.hpp"

namespace gyrochain {

namespace {

constexpr std::size_t nf = tolerance_figure_count;
using Figures = std::array<double, nf>;
using cd = std::complex<double>;

// ---- random numbers (Eq. 7.12) ----------------------------------------------------------------

constexpr std::uint64_t golden = 0x9E3779B97F4A7C15ULL;

constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Trial t has its own SplitMix64 stream, started from (seed, t) alone: no generator is shared
// between trials, so the draws do not depend on which thread runs which trial.
void draw(std::uint64_t seed, long long t, double* x, std::size_t k) {
  std::uint64_t s = mix64(mix64(seed ^ 0x6A09E667F3BCC909ULL) + static_cast<std::uint64_t>(t) * golden);
  for (std::size_t i = 0; i < k; ++i) {
    s += golden;
    const std::uint64_t z = mix64(s);
    x[i] = static_cast<double>(z >> 11) * 0x1.0p-52 - 1.0;  // uniform in [-1, 1)
  }
}

// ---- parameters -------------------------------------------------------------------------------

// What a varied quantity is: a part figure (S0, V_NULL0), a value of the chain's element table,
// or the RNULL a trimmed board is fitted with (Eq. 7.18) where the design has none.
enum class Target { s0, v0, element, trimmed_rnull };

struct Param {
  ToleranceParameter p;
  Target target = Target::element;
  std::size_t row = 0;                     ///< Target::element: the row of the chain's table
  double ChainValues::*field = nullptr;    ///< where the closed form reads that row's value
};

// The closed form's value of a table row (Eqs. 1.2-1.9 read these elements alone).
double ChainValues::*closed_field(const std::string& name) {
  if (name == "RSEN1") return &ChainValues::rsen1_ohm;
  if (name == "RSEN2") return &ChainValues::rsen2_ohm;
  if (name == "ROUT") return &ChainValues::rout_ohm;
  if (name == "CMID") return &ChainValues::cmid_f;
  if (name == "COUT") return &ChainValues::cout_f;
  if (name == "REXT") return &ChainValues::rext_ohm;
  if (name == "RNULL") return &ChainValues::rnull_ohm;
  return nullptr;
}

// The part's figures, then the table's toleranced rows in tolerance_slots() order.
std::vector<Param> collect(const Design& d, const std::vector<ChainElement>& rows,
                           const std::optional<Distribution>& all = std::nullopt, bool trim = false) {
  std::vector<Param> out;
  auto law = [&d, &all](const std::string& name) { return all ? *all : parameter_distribution(d, name); };
  auto add = [&out, &law](const char* name, double nominal, double hw, bool absolute, Target target) {
    if (hw > 0.0) out.push_back({{name, nominal, hw, absolute, law(name)}, target});
  };
  const Part& p = d.part;
  add("S0", p.sensitivity_v_per_dps, p.sensitivity_tolerance, false, Target::s0);
  add("VNULL0", p.null_v, p.null_tolerance_v, true, Target::v0);
  // Trimmed per board (Eq. 7.18), RNULL is the part fitted to each board, with its tolerance
  // (the design's, or the 1 % default of an RNULL in a design file), after the support components.
  bool trimmed = !trim || d.rnull.has_value();
  for (const std::size_t i : tolerance_slots(rows)) {
    const ChainElement& r = rows[i];
    if (!trimmed && r.role == ElementRole::stage) {
      add("RNULL", 0.0, 0.01, false, Target::trimmed_rnull);
      trimmed = true;
    }
    const std::string& name = r.element.name;
    out.push_back({{name, r.element.value, r.tolerance, false, law(name)}, Target::element, i, closed_field(name)});
  }
  if (!trimmed) add("RNULL", 0.0, 0.01, false, Target::trimmed_rnull);
  return out;
}

// Eq. 7.16: the uniform draws u (2k of them, the first k as Eq. 7.12 takes them) to deviations x;
// a normal quantity takes z = r cos(2 pi u2) from (1 - u_i)/2 in (0, 1] and (u_{k+i} + 1)/2.
void deviations(const std::vector<Param>& ps, const double* u, double* x) {
  const std::size_t k = ps.size();
  for (std::size_t i = 0; i < k; ++i) {
    const Distribution& dist = ps[i].p.distribution;
    if (dist.kind == DistributionKind::uniform) {
      x[i] = u[i];
      continue;
    }
    const double u1 = (1.0 - u[i]) / 2.0, u2 = (u[k + i] + 1.0) / 2.0;
    double z[2];
    box_muller(&u1, &u2, 1, z);
    x[i] = z[0] / dist.k_sigma;
  }
}

double perturbed(const Param& q, double x) {
  return q.p.absolute ? q.p.nominal + x * q.p.half_width : q.p.nominal * (1.0 + x * q.p.half_width);
}

// ---- fast -3 dB of a state space through its pole-residue form ---------------------------------

// The search of Transfer::bandwidth_hz (Eq. 2.7) on the one modal form, H(s) = D + sum r_i/(s - p_i)
// (detail::ModalForm, transfer.hpp; Eq. 7.15), whose |H| in real arithmetic costs O(n) per
// frequency instead of a complex LU; checked against the direct solve, and left to Transfer when
// the two disagree (near-repeated poles give ill-conditioned eigenvectors).
// |H(j 2 pi f)| of output 0 by one direct solve of (sI - A) x = B (Eq. 2.9a): the check of the
// modal sum below, without the Transfer (and its own modal form) a trial does not need.
double direct_gain(const StateSpace& ss, double f_hz) {
  Eigen::MatrixXcd m = -ss.a.cast<cd>();
  m.diagonal().array() += cd(0.0, two_pi * f_hz);
  const Eigen::VectorXcd x = m.partialPivLu().solve(ss.b.col(1).cast<cd>());
  return std::abs((ss.c.row(0).cast<cd>() * x)(0) + ss.d(0, 1));
}

// Where the modal sum misses the direct solve by more than 1e-10 of the DC gain (near poles with
// large residues that cancel, as a Sallen-Key cascade next to the output pole gives: ~1e-10 on the
// 4th-order example of issue 26), it still finds the crossing to about that: the search runs on
// it, and secant steps on ln f then solve |H(f)| = |H(0)|/sqrt(2) on the direct solve (Eq. 2.9a)
// to 1e-15 in ln f, a few solves instead of the search's hundreds. nullopt (Transfer decides)
// when the search is not referenced to DC, or the modal crossing is off by more than 1e-8 or the
// steps do not settle next to it.
template <class Gain>
std::optional<double> refined_bandwidth_hz(const StateSpace& ss, Gain& modal, double bound, double dc,
                                           const std::vector<double>& pm_sorted) {
  if (!(modal(0.0) > 1e-9 * bound)) return std::nullopt;
  const auto [lo, hi] = detail::bandwidth_search_limits(pm_sorted);
  const auto f3 = detail::minus_3db_hz(lo, hi, modal, bound);
  if (!f3) return std::nullopt;
  const double target = dc / std::sqrt(2.0), x_modal = std::log(*f3);
  auto r = [&](double x) { return direct_gain(ss, std::exp(x)) / target - 1.0; };
  double x0 = x_modal, r0 = r(x0);
  if (!(std::fabs(r0) <= 1e-8)) return std::nullopt;
  double x1 = x0 + 1e-7, r1 = r(x1);
  for (int i = 0; i < 8 && r1 != 0.0 && r1 != r0; ++i) {
    const double x2 = x1 - r1 * (x1 - x0) / (r1 - r0);
    x0 = x1, r0 = r1, x1 = x2, r1 = r(x1);
    if (std::fabs(x1 - x0) <= 1e-15 * std::max(1.0, std::fabs(x1))) break;
  }
  if (!(std::fabs(x1 - x_modal) <= 1e-6 && std::fabs(r1) <= 1e-12)) return std::nullopt;
  return std::exp(x1);
}

double fast_bandwidth_hz(const StateSpace& ss) {
  const std::optional<detail::ModalForm> m = detail::modal_form(ss, 0, detail::ModalSolve::lu);
  if (!m) return Transfer(ss, 0).bandwidth_hz();
  auto h = [&m](double f) { return m->magnitude(f); };
  const std::vector<double> pm = m->pole_magnitudes_hz();
  const double bound = m->gain_bound(), slope = m->slope_bound_per_hz();
  // The search compares |H| with |H(0)|/sqrt(2), so the modal form must hold to 1e-10 of the DC
  // gain, not of |H| itself: at a far pole (an op-amp's GBW, 1 MHz) |H| is 1e-17 of the DC gain
  // and the sum's rounding there, far below the -3 dB level, is no error in the bandwidth.
  // Where it misses, the modal search is refined on the direct solve (refined_bandwidth_hz).
  const double dc = direct_gain(ss, 0.0);
  for (double f : {0.0, pm.front(), pm.back()}) {
    const double direct = f == 0.0 ? dc : direct_gain(ss, f);
    if (!(std::fabs(h(f) - direct) <= 1e-10 * std::max(direct, dc) + 1e-300)) {
      if (const auto f3 = refined_bandwidth_hz(ss, h, bound, dc, pm)) return *f3;
      return Transfer(ss, 0).bandwidth_hz();
    }
  }
  const auto [lo, hi] = detail::bandwidth_search_limits(pm);
  if (const auto f = detail::minus_3db_hz(lo, hi, h, bound, slope)) return *f;
  return Transfer(ss, 0).bandwidth_hz();  // throws the solver's own message
}

// dc_output(ss, 0) and dc_output(ss, 1) (Eq. 2.6) from one factorization of A: the same solves.
void dc_outputs(const StateSpace& ss, Eigen::VectorXd& y0, Eigen::VectorXd& y1) {
  const Eigen::Vector2d u0(1.0, 0.0), u1(1.0, 1.0);
  if (ss.order() == 0) {
    y0 = ss.d * u0;
    y1 = ss.d * u1;
    return;
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(ss.a);
  if (!lu.isInvertible()) {
    y0 = dc_output(ss, 0.0);  // throws its message
    return;
  }
  const Eigen::VectorXd x0 = lu.solve(-(ss.b * u0)), x1 = lu.solve(-(ss.b * u1));
  y0 = ss.c * x0 + ss.d * u0;
  y1 = ss.c * x1 + ss.d * u1;
}

// ---- the chain's range ------------------------------------------------------------------------

// Every node node_limits() limits (RATEOUT, op-amp swings, the ADC span at the output node) with
// its tightest lower and upper limit, for the chain's range of Eq. 8.2 in each trial.
struct LimitedNode {
  std::string node;
  double lo_v = -std::numeric_limits<double>::infinity();
  double hi_v = std::numeric_limits<double>::infinity();
};

std::vector<LimitedNode> node_bounds(const Design& d) {
  std::vector<LimitedNode> out;
  for (const NodeLimit& l : node_limits(d)) {
    auto it = std::find_if(out.begin(), out.end(), [&l](const LimitedNode& n) { return n.node == l.node; });
    if (it == out.end()) it = out.insert(out.end(), LimitedNode{l.node});
    if (l.upper) it->hi_v = std::min(it->hi_v, l.limit_v);
    else it->lo_v = std::max(it->lo_v, l.limit_v);
  }
  return out;
}

// ---- one trial --------------------------------------------------------------------------------

struct EvalSettings {
  std::optional<Distribution> all;
  bool trim = false;
  std::optional<ESeries> trim_series;
};

class Evaluator {
 public:
  Evaluator(const Chain& c, bool netlist, const EvalSettings& s = {})
      : design_(c.design()), rows_(c.elements()), net_(c.netlist()), outputs_(c.state_space().outputs),
        plan_(net_, outputs_), trial_(net_, outputs_), part_(c.design().part), nominal_(chain_values(c.design())), params_(collect(design_, rows_, s.all, s.trim)),
        netlist_(netlist), limited_(node_bounds(design_)), trim_(s.trim), trim_series_(s.trim_series),
        target_null_v_(closed_form(design_.part, nominal_).null_v) {
    for (std::size_t i = 0; i < params_.size(); ++i)
      if (params_[i].p.name == "RNULL") rnull_param_ = static_cast<int>(i);
    auto row = [this](const char* name) {
      for (std::size_t i = 0; i < rows_.size(); ++i)
        if (rows_[i].element.name == name) return static_cast<int>(i);
      return -1;
    };
    part_rout_ohm_ = design_.part.internal("ROUT").value;
    vdem_ = row("VDEM");
    rsen1_ = row("RSEN1");
    rsen2_ = row("RSEN2");
    rout_ = row("ROUT");
    cmid_ = row("CMID");
    rext_ = row("REXT");
    rnull_ = row("RNULL");
  }
  std::size_t size() const { return params_.size(); }
  double target_null_v() const { return target_null_v_; }
  const std::vector<Param>& params() const { return params_; }

  Figures operator()(const double* x) { return netlist_ ? netlist(x) : closed(x); }
  /// A Monte Carlo trial: as operator(), the netlist's state space by the trial reduction where
  /// it vouches for the values (Eq. 3.11), else by the full one.
  Figures trial(const double* x) { return netlist_ ? netlist(x, true) : closed(x); }

 private:
  // Eqs. 1.2-1.9 (closed_form.hpp, inline): the fast path for designs without stages.
  Figures closed(const double* x) const {
    ChainValues v = nominal_;
    for (std::size_t i = 0; i < params_.size(); ++i) {
      const Param& q = params_[i];
      if (q.target == Target::s0) v.s0_v_per_dps = perturbed(q, x[i]);
      else if (q.target == Target::v0) v.null0_v = perturbed(q, x[i]);
      else if (q.target == Target::element) v.*q.field = perturbed(q, x[i]);
    }
    if (trim_) {
      const NullTrim t = trim(v.null0_v, v.rout_ohm, v.rext_ohm, x);
      v.rnull_ohm = t.rnull_ohm.value_or(0.0);
      v.rnull_to = t.rail;
    }
    const ClosedForm f = closed_form(design_.part, v);
    // The closed form serves designs whose only limited node is RATEOUT (Eq. 7.15): its swing
    // and, when the design has an ADC there, the ADC span (Eq. 8.2).
    const RateSpan range = node_rate_span(f.null_v, f.sensitivity_v_per_dps, limited_[0].lo_v, limited_[0].hi_v);
    const double rated = trial_rated_dps(v.rout_ohm, v.rext_ohm);
    return {to_mv_per_dps(f.sensitivity_v_per_dps), f.null_v, f.bandwidth_hz, f.f_mid_hz,
            std::max(range.min_dps, -rated), std::min(range.max_dps, rated)};
  }

  // The trial's rated range (Eq. 1.16): the part's rating x ROUT/ROUT' at the trial's ROUT and
  // REXT (0: none). The range figures are the usable range, the swing range within it (issue 26).
  double trial_rated_dps(double rout_ohm, double rext_ohm) const {
    // The part's ROUT/ROUT' is the trial's: ROUT' scaled by the part's ROUT over the trial's.
    return rated_range_dps(design_.part, part_rout_ohm_, rout_eff_ohm(rout_ohm, rext_ohm) * part_rout_ohm_ / rout_ohm);
  }

  double nominal_of(int row) const { return row < 0 ? 0.0 : rows_[static_cast<std::size_t>(row)].element.value; }

  // A trial re-solves the chain's own netlist with the trial's values written into it: the
  // table's rows, and the demodulator source the part's S0, V_NULL0, RSEN and ROUT trim
  // (Eq. 1.1). Only a trimmed RNULL (Eq. 7.18), which a board may or may not get, changes the
  // netlist's elements; that netlist is rebuilt from the table.
  Figures netlist(const double* x, bool fast = false) {
    const Part& p0 = design_.part;
    part_.sensitivity_v_per_dps = p0.sensitivity_v_per_dps;
    part_.null_v = p0.null_v;
    double rsen1 = nominal_of(rsen1_), rsen2 = nominal_of(rsen2_), rout = nominal_of(rout_);
    double cmid = nominal_of(cmid_);
    for (std::size_t i = 0; i < params_.size(); ++i) {
      const Param& q = params_[i];
      const double v = perturbed(q, x[i]);
      if (q.target == Target::s0) part_.sensitivity_v_per_dps = v;
      else if (q.target == Target::v0) part_.null_v = v;
      else if (q.target == Target::element) {
        net_.set_value_at(q.row, v);
        const auto r = static_cast<int>(q.row);
        if (r == rsen1_) rsen1 = v;
        else if (r == rsen2_) rsen2 = v;
        else if (r == rout_) rout = v;
        else if (r == cmid_) cmid = v;
      }
    }
    const Demodulator dem = demodulator_trim(part_, rsen1, rsen2, rout);
    net_.set_value_at(static_cast<std::size_t>(vdem_), part_.vref_v + dem.offset_v, dem.gain_v_per_dps);
    StateSpace& ss = ss_;
    Eigen::VectorXd& y0 = y0_;
    Eigen::VectorXd& y1 = y1_;
    if (trim_) {
      const double rext = rext_ < 0 ? 0.0 : net_.elements()[static_cast<std::size_t>(rext_)].value;
      const NullTrim t = trim(part_.null_v, rout, rext, x);
      const Netlist n = trimmed_netlist(t);
      ss = solve([&n, this] { return state_space(n, outputs_); });
      dc_outputs(ss, y0, y1);
    } else if (!(fast && trial_.solve(net_, ss, y0, y1))) {
      ss = solve([this] { return plan_.solve(net_); });
      dc_outputs(ss, y0, y1);
    }
    Figures out;
    out[0] = to_mv_per_dps(y1(0) - y0(0));
    out[1] = y0(0);
    out[2] = fast_bandwidth_hz(ss);
    out[3] = f_mid_hz(rsen1, rsen2, cmid);  // Eq. 1.5
    // The chain's range (Eq. 8.2): the tightest side over every limited node, from outputs 2...
    out[4] = -std::numeric_limits<double>::infinity();
    out[5] = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < limited_.size(); ++i) {
      const auto k = static_cast<Eigen::Index>(i) + chain_limited_output_offset;
      const RateSpan span = node_rate_span(y0(k), y1(k) - y0(k), limited_[i].lo_v, limited_[i].hi_v);  // Eq. 8.1
      out[4] = std::max(out[4], span.min_dps);
      out[5] = std::min(out[5], span.max_dps);
    }
    const double rext = rext_ < 0 ? 0.0 : net_.elements()[static_cast<std::size_t>(rext_)].value;
    const double rated = trial_rated_dps(rout, rext);  // Eq. 1.16: the usable range
    out[4] = std::max(out[4], -rated);
    out[5] = std::min(out[5], rated);
    return out;
  }

  // The trial's netlist with the board's fitted RNULL (or none) in the table's RNULL place:
  // after REXT (or COUT), before the part's own elements and the stages.
  Netlist trimmed_netlist(const NullTrim& t) const {
    const std::vector<Element>& el = net_.elements();
    Netlist n;
    const int after = rext_ >= 0 ? rext_ : row_of("COUT");
    for (std::size_t i = 0; i < el.size(); ++i) {
      if (static_cast<int>(i) == rnull_) continue;
      n.add(el[i]);
      if (static_cast<int>(i) == after && t.rnull_ohm) {
        Element e;
        e.kind = ElementKind::resistor;
        e.name = "RNULL";
        e.nodes = {"sumj", t.rail == NullRail::gnd ? "gnd" : "vs"};
        e.value = *t.rnull_ohm;
        n.add(std::move(e));
      }
    }
    return n;
  }

  int row_of(const char* name) const {
    for (std::size_t i = 0; i < rows_.size(); ++i)
      if (rows_[i].element.name == name) return static_cast<int>(i);
    return -1;
  }

  // The trial's state space, its refusals naming the design's file.
  template <class Solve>
  StateSpace solve(Solve&& reduce) const {
    StateSpace ss;
    try {
      ss = reduce();
    } catch (const CircuitError& e) {
      throw CircuitError(e.location().in_file(where()), e.detail());
    } catch (const NumericalError& e) {
      throw NumericalError(e.location().in_file(where()), e.detail());
    }
    if (!ss.no_dc_path.empty()) throw CircuitError(Location{.file = where()}, ss.no_dc_path);
    return ss;
  }

  const std::string& where() const { return design_.file.empty() ? design_.name : design_.file; }

  // Eq. 7.18: the board's null at RATEOUT without RNULL (Eq. 1.4 with its own V_NULL0, ROUT and
  // REXT: the closed form the netlist reproduces), the RNULL that trim_rnull picks for it, and
  // that part's own tolerance.
  NullTrim trim(double null0_v, double rout_ohm, double rext_ohm, const double* x) const {
    const double rout_eff = rout_eff_ohm(rout_ohm, rext_ohm);
    const double measured = chain_null_v(design_.part.vref_v, null0_v, rout_eff / rout_ohm, 0.0);
    NullTrim t = trim_rnull(design_, measured, target_null_v_, trim_series_);
    const int i = rnull_param_;
    if (t.rnull_ohm && i >= 0) *t.rnull_ohm *= 1.0 + x[i] * params_[static_cast<std::size_t>(i)].p.half_width;
    return t;
  }

  const Design& design_;
  const std::vector<ChainElement>& rows_;
  Netlist net_;
  std::vector<std::string> outputs_;
  detail::StateSpacePlan plan_;  ///< net_'s structure, checked once: a trial only changes values
  detail::TrialSolver trial_;    ///< the Monte Carlo's reduction of net_ (Eq. 3.11)
  StateSpace ss_;                ///< a trial's state space and DC outputs, kept for their storage
  Eigen::VectorXd y0_, y1_;
  Part part_;
  double part_rout_ohm_ = 0.0;  ///< the part's nominal ROUT (ohm), for the trials' rated range
  ChainValues nominal_;
  std::vector<Param> params_;
  bool netlist_;
  std::vector<LimitedNode> limited_;
  int rnull_param_ = -1;
  int vdem_ = -1, rsen1_ = -1, rsen2_ = -1, rout_ = -1, cmid_ = -1, rext_ = -1, rnull_ = -1;
  bool trim_ = false;
  std::optional<ESeries> trim_series_;
  double target_null_v_ = 0.0;
};

// Eq. 7.15: the closed form serves designs without stages whose output is RATEOUT (so RATEOUT,
// with the ADC span when there is an ADC, is the only limited node).
bool use_netlist(const Chain& c, bool force) { return force || !c.closed_form(); }

// ---- parallel trials --------------------------------------------------------------------------

// Run fn(evaluator, worker, block) for every block, the blocks taken by the workers (one per
// evaluator) from a shared counter; per-block work is sequential, so anything accumulated per
// block is the same on any thread count.
template <class BlockFn>
void for_blocks(std::vector<Evaluator>& evs, long long nblocks, BlockFn&& fn,
                const std::function<void(long long)>& on_block = {}) {
  std::atomic<long long> next{0}, finished{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::mutex m;
  auto work = [&](std::size_t tid) {
    try {
      for (long long b = next++; b < nblocks && !stop; b = next++) {
        fn(evs[tid], tid, b);
        const long long done = ++finished;
        if (tid == 0 && on_block) on_block(done);  // the calling thread only
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(m);
      if (!error) error = std::current_exception();
      stop = true;
    }
  };
  // Where threads cannot be started (a single-threaded build, a WebAssembly page without
  // workers), the calling thread takes every block: the blocks are shared through `next`, and
  // the results do not depend on who ran them.
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < evs.size(); ++t) {
    try {
      pool.emplace_back(work, t);
    } catch (const std::system_error&) {
      break;
    }
  }
  work(0);
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

constexpr long long block_trials = 8192;

struct Moments {
  long long n = 0;
  Figures mean{}, m2{}, mn{}, mx{};
};

void merge(Moments& a, const Moments& b) {
  if (b.n == 0) return;
  if (a.n == 0) {
    a = b;
    return;
  }
  const double n = static_cast<double>(a.n + b.n);
  for (std::size_t f = 0; f < nf; ++f) {
    const double delta = b.mean[f] - a.mean[f];
    a.mean[f] += delta * static_cast<double>(b.n) / n;
    a.m2[f] += b.m2[f] + delta * delta * static_cast<double>(a.n) * static_cast<double>(b.n) / n;
    a.mn[f] = std::min(a.mn[f], b.mn[f]);
    a.mx[f] = std::max(a.mx[f], b.mx[f]);
  }
  a.n += b.n;
}

// One pass over the trials (Eq. 7.12): moments and extremes per block, merged in block order,
// spec counts, and every trial's figures in trial order for the percentiles.
struct TrialTotals {
  Moments moments;
  long long all_specs = 0;
  std::vector<long long> per_spec;
  std::array<std::vector<double>, nf> values;
  bool stopped = false;  // more than o.stop_after_failures trials missed a spec: the rest is not filled
};

TrialTotals run_trials(std::vector<Evaluator>& evs, const ToleranceOptions& o) {
  const long long n = o.trials, nblocks = (n + block_trials - 1) / block_trials;
  const std::size_t k = evs[0].size(), ns = o.specs.size();
  TrialTotals tt;
  for (auto& v : tt.values) v.resize(static_cast<std::size_t>(n));
  std::vector<Moments> blocks(static_cast<std::size_t>(nblocks));
  std::vector<long long> pass_all(static_cast<std::size_t>(nblocks), 0), pass_spec(static_cast<std::size_t>(nblocks) * ns, 0);
  // ToleranceOptions::stop_after_failures: the trials that miss a spec, counted over every block.
  // The count only grows and ends the same whoever ran which trial, so a run stops exactly when
  // the whole run would have more than that many; a run that does not stop is the plain one.
  const long long most = ns > 0 ? o.stop_after_failures : -1;
  std::atomic<long long> failures{0};
  for_blocks(evs, nblocks, [&](Evaluator& ev, std::size_t, long long b) {
    std::vector<double> u(2 * k), x(k);
    Moments mo;
    const long long t0 = b * block_trials, t1 = std::min(n, t0 + block_trials);
    for (long long t = t0; t < t1; ++t) {
      if (most >= 0 && failures.load(std::memory_order_relaxed) > most) return;
      draw(o.seed, t, u.data(), 2 * k);
      deviations(ev.params(), u.data(), x.data());
      const Figures fg = ev.trial(x.data());
      for (std::size_t f = 0; f < nf; ++f)
        if (!std::isfinite(fg[f]))
          throw NumericalError(fmt::format("tolerance trial {}: {} is not finite", t, tolerance_figure_names()[f]));
      ++mo.n;
      for (std::size_t f = 0; f < nf; ++f) {  // Welford (Eq. 7.13)
        const double d = fg[f] - mo.mean[f];
        mo.mean[f] += d / static_cast<double>(mo.n);
        mo.m2[f] += d * (fg[f] - mo.mean[f]);
        mo.mn[f] = mo.n == 1 ? fg[f] : std::min(mo.mn[f], fg[f]);
        mo.mx[f] = mo.n == 1 ? fg[f] : std::max(mo.mx[f], fg[f]);
        tt.values[f][static_cast<std::size_t>(t)] = fg[f];
      }
      bool all = true;
      for (std::size_t i = 0; i < ns; ++i) {
        const double v = fg[o.specs[i].figure];
        const bool ok = v >= o.specs[i].lo && v <= o.specs[i].hi;
        all = all && ok;
        if (ok) ++pass_spec[static_cast<std::size_t>(b) * ns + i];
      }
      if (all) ++pass_all[static_cast<std::size_t>(b)];
      if (most >= 0 && !(all && (!o.also_passes || o.also_passes(x.data(), fg.data()))))
        failures.fetch_add(1, std::memory_order_relaxed);
    }
    blocks[static_cast<std::size_t>(b)] = mo;
  }, [&](long long done_blocks) {
    if (o.progress) o.progress(std::min(n, done_blocks * block_trials), n);
  });
  tt.stopped = most >= 0 && failures.load() > most;
  if (tt.stopped) return tt;
  tt.per_spec.assign(ns, 0);
  for (long long b = 0; b < nblocks; ++b) {
    merge(tt.moments, blocks[static_cast<std::size_t>(b)]);
    tt.all_specs += pass_all[static_cast<std::size_t>(b)];
    for (std::size_t i = 0; i < ns; ++i) tt.per_spec[i] += pass_spec[static_cast<std::size_t>(b) * ns + i];
  }
  return tt;
}

// p01, p50, p99 of v (Eq. 7.13): linear between the order statistics at h = (n - 1) p. The
// order statistics come from nth_element, rank by rank upwards, which reorders v.
std::array<double, 3> percentiles(std::vector<double>& v) {
  const long long n = static_cast<long long>(v.size());
  const std::array<double, 3> probs = {0.01, 0.50, 0.99};
  std::array<long long, 3> lo{};
  std::array<double, 3> frac{};
  std::vector<long long> ranks;
  for (std::size_t j = 0; j < probs.size(); ++j) {
    const double h = static_cast<double>(n - 1) * probs[j];
    lo[j] = static_cast<long long>(std::floor(h));
    frac[j] = h - static_cast<double>(lo[j]);
    ranks.push_back(lo[j]);
    if (lo[j] + 1 < n) ranks.push_back(lo[j] + 1);
  }
  std::sort(ranks.begin(), ranks.end());
  ranks.erase(std::unique(ranks.begin(), ranks.end()), ranks.end());
  auto first = v.begin();
  for (long long rank : ranks) {
    const auto nth = v.begin() + static_cast<std::ptrdiff_t>(rank);
    std::nth_element(first, nth, v.end());
    first = nth + 1;
  }
  std::array<double, 3> out{};
  for (std::size_t j = 0; j < probs.size(); ++j) {
    const double a = v[static_cast<std::size_t>(lo[j])];
    out[j] = lo[j] + 1 < n ? a + frac[j] * (v[static_cast<std::size_t>(lo[j] + 1)] - a) : a;
  }
  return out;
}

// Worst-case corners (Eq. 7.14): the lowest and highest figures over the corners evaluated.
struct Corners {
  Figures lo{}, hi{};
  long long count = 0;
  CornerMethod method = CornerMethod::all_corners;
};

Corners all_corners(std::vector<Evaluator>& evs, const Figures& nominal) {
  const std::size_t k = evs[0].size();
  Corners c{nominal, nominal, 1LL << k, CornerMethod::all_corners};
  // The corners run on the workers too; min and max do not depend on the order.
  const long long per_block = 64, cblocks = (c.count + per_block - 1) / per_block;
  std::vector<Figures> blo(static_cast<std::size_t>(cblocks), nominal), bhi(static_cast<std::size_t>(cblocks), nominal);
  for_blocks(evs, cblocks, [&](Evaluator& ev, std::size_t, long long b) {
    std::vector<double> x(k);
    Figures& lo = blo[static_cast<std::size_t>(b)];
    Figures& hi = bhi[static_cast<std::size_t>(b)];
    for (long long corner = b * per_block; corner < std::min(c.count, (b + 1) * per_block); ++corner) {
      for (std::size_t i = 0; i < k; ++i) x[i] = (corner >> i) & 1 ? 1.0 : -1.0;
      const Figures fg = ev(x.data());
      for (std::size_t f = 0; f < nf; ++f) {
        lo[f] = std::min(lo[f], fg[f]);
        hi[f] = std::max(hi[f], fg[f]);
      }
    }
  });
  for (long long b = 0; b < cblocks; ++b)
    for (std::size_t f = 0; f < nf; ++f) {
      c.lo[f] = std::min(c.lo[f], blo[static_cast<std::size_t>(b)][f]);
      c.hi[f] = std::max(c.hi[f], bhi[static_cast<std::size_t>(b)][f]);
    }
  return c;
}

// Eq. 7.17: each quantity alone at +/- its deviation's standard deviation, the others at nominal.
void contributions(Evaluator& ev, ToleranceResult& r) {
  const std::size_t k = ev.size();
  std::vector<double> x(k, 0.0);
  std::array<double, nf> var{};
  for (std::size_t i = 0; i < k; ++i) {
    const double s = deviation_sigma(ev.params()[i].p.distribution);
    x[i] = s;
    const Figures up = ev(x.data());
    x[i] = -s;
    const Figures dn = ev(x.data());
    x[i] = 0.0;
    ToleranceContribution c;
    c.parameter = ev.params()[i].p.name;
    for (std::size_t f = 0; f < nf; ++f) {
      c.sigma[f] = (up[f] - dn[f]) / 2.0;
      var[f] += c.sigma[f] * c.sigma[f];
    }
    r.contributions.push_back(c);
  }
  for (std::size_t f = 0; f < nf; ++f) {
    r.linear_std[f] = std::sqrt(var[f]);
    for (auto& c : r.contributions) c.share_percent[f] = var[f] > 0.0 ? 100.0 * c.sigma[f] * c.sigma[f] / var[f] : 0.0;
  }
}

// Above 12 quantities: per figure, every quantity at the extreme its central difference at
// +/- half the tolerance points to, both ways.
Corners per_figure_extremes(Evaluator& ev, const Figures& nominal) {
  const std::size_t k = ev.size();
  Corners c{nominal, nominal, 0, CornerMethod::per_figure_extremes};
  std::vector<std::array<double, nf>> slope(k);
  std::vector<double> x(k, 0.0);
  for (std::size_t i = 0; i < k; ++i) {
    x[i] = 0.5;
    const Figures up = ev(x.data());
    x[i] = -0.5;
    const Figures dn = ev(x.data());
    x[i] = 0.0;
    for (std::size_t f = 0; f < nf; ++f) slope[i][f] = up[f] - dn[f];
    c.count += 2;
  }
  for (std::size_t f = 0; f < nf; ++f)
    for (double dir : {-1.0, 1.0}) {
      for (std::size_t i = 0; i < k; ++i) x[i] = slope[i][f] == 0.0 ? 0.0 : (slope[i][f] > 0.0 ? dir : -dir);
      const Figures fg = ev(x.data());
      ++c.count;
      for (std::size_t g = 0; g < nf; ++g) {
        c.lo[g] = std::min(c.lo[g], fg[g]);
        c.hi[g] = std::max(c.hi[g], fg[g]);
      }
    }
  return c;
}

}  // namespace

const std::array<const char*, tolerance_figure_count>& tolerance_figure_names() {
  static const std::array<const char*, tolerance_figure_count> names = {
      "sensitivity_mv_per_dps", "null_v", "bandwidth_hz", "f_mid_hz", "range_min_dps", "range_max_dps"};
  return names;
}

const ToleranceContribution& largest_contribution(const ToleranceResult& r, ToleranceFigure figure) {
  if (r.contributions.empty()) throw InputError("contributions", "the tolerance result has no contributions");
  const auto i = static_cast<std::size_t>(figure);
  return *std::max_element(r.contributions.begin(), r.contributions.end(),
                           [i](const auto& a, const auto& b) { return a.share_percent[i] < b.share_percent[i]; });
}

const char* to_string(TolerancePath path) { return path == TolerancePath::netlist ? "netlist" : "closed_form"; }

const char* trim_series_name(const std::optional<ESeries>& series) { return series ? to_string(*series) : "exact"; }

const char* to_string(TrialDistribution distribution) {
  switch (distribution) {
    case TrialDistribution::uniform: return "uniform";
    case TrialDistribution::normal: return "normal";
    case TrialDistribution::mixed: return "mixed";
  }
  return "uniform";
}

const char* to_string(CornerMethod method) {
  return method == CornerMethod::per_figure_extremes ? "per_figure_extremes" : "all_corners";
}

std::size_t tolerance_figure_index(const std::string& name) {
  const auto& n = tolerance_figure_names();
  for (std::size_t i = 0; i < n.size(); ++i)
    if (name == n[i]) return i;
  // Every sensitivity a command prints or takes is in mV/(deg/s) (docs/file-formats.md).
  if (name == "sensitivity_v_per_dps")
    throw InputError("unknown figure \"sensitivity_v_per_dps\": the sensitivity figure is sensitivity_mv_per_dps, "
                     "in mV/(deg/s)");
  std::string list;
  for (const char* s : n) list += (list.empty() ? "" : ", ") + std::string(s);
  throw InputError("unknown figure \"" + name + "\" (allowed: " + list + ")");
}

NullTrim trim_rnull(const Design& design, double measured_null_v, double target_null_v,
                    const std::optional<ESeries>& series) {
  NullTrim t = rnull_for_shift(design.part, rout_eff_ohm(design), target_null_v - measured_null_v);  // Eq. 7.6
  if (t.rnull_ohm && series) t.rnull_ohm = eseries_nearest(*t.rnull_ohm, *series);
  return t;
}

Distribution parameter_distribution(const Design& design, const std::string& name) {
  std::string key = name;
  for (char& c : key) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (const auto it = design.distributions.find(key); it != design.distributions.end()) return it->second;
  if (const auto it = design.distributions.find("*"); it != design.distributions.end()) return it->second;
  return {};
}

double deviation_sigma(const Distribution& distribution) {
  return distribution.kind == DistributionKind::uniform ? 1.0 / std::sqrt(3.0) : 1.0 / distribution.k_sigma;
}

std::vector<ToleranceParameter> tolerance_parameters(const Design& design, const std::optional<Distribution>& distribution) {
  std::vector<ToleranceParameter> out;
  for (const Param& q : collect(design, chain_elements(design), distribution)) out.push_back(q.p);
  return out;
}

std::vector<double> tolerance_deviations(const std::vector<ToleranceParameter>& parameters, std::uint64_t seed,
                                         long long trial) {
  std::vector<Param> ps;
  for (const auto& p : parameters) ps.push_back({p});
  const std::size_t k = ps.size();
  std::vector<double> u(2 * k), x(k);
  draw(seed, trial, u.data(), 2 * k);
  deviations(ps, u.data(), x.data());
  return x;
}

std::array<double, tolerance_figure_count> tolerance_figures(const Chain& chain, const std::vector<double>& x,
                                                             bool force_netlist) {
  Evaluator ev(chain, use_netlist(chain, force_netlist));
  if (x.size() != ev.size())
    throw InputError(fmt::format("tolerance_figures: expected {} deviations, got {}", ev.size(), x.size()));
  return ev(x.data());
}

ToleranceResult run_tolerance(const Chain& chain, const ToleranceOptions& o) {
  // Every trial's figures are kept for the percentiles: the cap bounds that memory
  // (6 doubles a trial, 480 MB at the cap).
  if (o.trials < 1) throw InputError("trials", fmt::format("must be at least 1, got {}", o.trials));
  if (o.trials > max_tolerance_trials)
    throw InputError("trials", fmt::format("at most {}, got {}", max_tolerance_trials, o.trials));
  for (const auto& s : o.specs) {
    if (s.figure >= nf) throw InputError("spec: figure index out of range");
    if (!(s.lo <= s.hi)) throw InputError(fmt::format("spec on {}: LO must not exceed HI", tolerance_figure_names()[s.figure]));
  }
  const bool netlist = use_netlist(chain, o.force_netlist);
  const long long n = o.trials;
  const long long nblocks = (n + block_trials - 1) / block_trials;
  unsigned threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<long long>({static_cast<long long>(threads), nblocks, 256}));
  std::vector<Evaluator> evs;
  evs.reserve(threads);
  if (o.distribution && o.distribution->kind == DistributionKind::normal &&
      !(o.distribution->k_sigma > 0.0 && o.distribution->k_sigma <= 100.0))
    throw InputError("k_sigma", fmt::format("must be in (0, 100], got {}", o.distribution->k_sigma));
  const EvalSettings settings{o.distribution, o.trim_null, o.trim_series};
  for (unsigned t = 0; t < threads; ++t) evs.emplace_back(chain, netlist, settings);
  const std::size_t k = evs[0].size();

  ToleranceResult r;
  r.trials = n;
  r.seed = o.seed;
  r.threads = threads;
  r.method = netlist ? TolerancePath::netlist : TolerancePath::closed_form;
  for (const Param& q : evs[0].params()) r.parameters.push_back(q.p);
  if (o.trim_null) {
    r.trim_target_null_v = evs[0].target_null_v();
    r.trim_series = o.trim_series;
  }
  {
    bool any_uniform = false, any_normal = false;
    for (const auto& p : r.parameters)
      (p.distribution.kind == DistributionKind::uniform ? any_uniform : any_normal) = true;
    r.distribution = any_normal ? (any_uniform ? TrialDistribution::mixed : TrialDistribution::normal)
                                : TrialDistribution::uniform;
  }
  if (k == 0) r.warnings.push_back("no component or part figure has a tolerance: every trial is the nominal design");

  const std::vector<double> zero(k, 0.0);
  const Figures nominal = evs[0](zero.data());
  TrialTotals tt = run_trials(evs, o);
  if (tt.stopped) {
    r.stopped = true;
    return r;
  }
  const Corners corners = k <= 12 ? all_corners(evs, nominal) : per_figure_extremes(evs[0], nominal);
  r.corner_method = corners.method;
  contributions(evs[0], r);
  r.corners = corners.count;
  const Moments& total = tt.moments;
  for (std::size_t f = 0; f < nf; ++f) {
    if (o.keep_values) r.values[f] = tt.values[f];  // trial order, before percentiles() reorders it
    const std::array<double, 3> pct = percentiles(tt.values[f]);
    tt.values[f] = {};
    FigureStatistics& s = r.figures[f];
    s.nominal = nominal[f];
    s.mean = total.mean[f];
    s.std = n > 1 ? std::sqrt(total.m2[f] / static_cast<double>(n - 1)) : 0.0;
    s.p01 = pct[0];
    s.p50 = pct[1];
    s.p99 = pct[2];
    s.min = total.mn[f];
    s.max = total.mx[f];
    s.worst_low = std::min(corners.lo[f], s.min);
    s.worst_high = std::max(corners.hi[f], s.max);
  }
  if (!o.specs.empty()) {
    r.yield_percent = 100.0 * static_cast<double>(tt.all_specs) / static_cast<double>(n);
    for (long long c : tt.per_spec) r.spec_yield_percent.push_back(100.0 * static_cast<double>(c) / static_cast<double>(n));
  }
  return r;
}

}  // namespace gyrochain
