// Tolerance analysis: seeded Monte Carlo on std::thread workers, order-independent statistics,
// worst-case corners; closed-form fast path and netlist path (docs/theory.md section 7).
#include "gyrochain/tolerance.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <complex>
#include <exception>
#include <mutex>
#include <thread>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <fmt/core.h>

#include "gyrochain/error.hpp"
#include "gyrochain/netlist.hpp"
#include "gyrochain/statespace.hpp"
#include "gyrochain/transfer.hpp"
#include "gyrochain/units.hpp"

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

enum class Slot { s0, v0, rsen1, rsen2, rout, cmid, cout, rext, rnull, stage };

struct Param {
  ToleranceParameter p;
  Slot slot;
  std::size_t stage = 0;
};

std::vector<Param> collect(const Design& d) {
  std::vector<Param> out;
  auto add = [&out](const char* name, double nominal, double hw, bool absolute, Slot slot, std::size_t stage = 0) {
    if (hw > 0.0) out.push_back({{name, nominal, hw, absolute}, slot, stage});
  };
  const Part& p = d.part;
  add("S0", p.sensitivity_v_per_dps, p.sensitivity_tolerance, false, Slot::s0);
  add("VNULL0", p.null_v, p.null_tolerance_v, true, Slot::v0);
  add("RSEN1", p.rsen1.value, p.rsen1.tolerance, false, Slot::rsen1);
  add("RSEN2", p.rsen2.value, p.rsen2.tolerance, false, Slot::rsen2);
  add("ROUT", p.rout.value, p.rout.tolerance, false, Slot::rout);
  add("CMID", d.cmid.value, d.cmid.tolerance, false, Slot::cmid);
  add("COUT", d.cout.value, d.cout.tolerance, false, Slot::cout);
  if (d.rext) add("REXT", d.rext->value, d.rext->tolerance, false, Slot::rext);
  if (d.rnull) add("RNULL", d.rnull->value, d.rnull->tolerance, false, Slot::rnull);
  for (std::size_t i = 0; i < d.stages.size(); ++i) {
    const StageElement& e = d.stages[i];
    const bool valued = e.kind == StageKind::resistor || e.kind == StageKind::capacitor ||
                        e.kind == StageKind::vsource || e.kind == StageKind::isource;
    if (valued && e.tolerance > 0.0 && e.value != 0.0)
      out.push_back({{e.name, e.value, e.tolerance, false}, Slot::stage, i});
  }
  return out;
}

double perturbed(const Param& q, double x) {
  return q.p.absolute ? q.p.nominal + x * q.p.half_width : q.p.nominal * (1.0 + x * q.p.half_width);
}

// ---- fast -3 dB of a state space through its pole-residue form ---------------------------------

// The same search as Transfer::bandwidth_hz (Eq. 2.7) on H(s) = D + sum r_i/(s - p_i), which
// costs O(n) per frequency instead of a complex LU; checked against the direct solve, and left
// to Transfer when the eigenvectors are ill-conditioned (near-repeated poles).
double fast_bandwidth_hz(const StateSpace& ss) {
  const Eigen::Index n = ss.order();
  const Transfer tf(ss, 0);
  if (n == 0) return tf.bandwidth_hz();
  Eigen::EigenSolver<Eigen::MatrixXd> es(ss.a, true);
  if (es.info() != Eigen::Success) return tf.bandwidth_hz();
  const Eigen::VectorXcd lam = es.eigenvalues();
  const Eigen::MatrixXcd v = es.eigenvectors();
  const Eigen::VectorXcd w = v.partialPivLu().solve(ss.b.col(1).cast<cd>());
  const Eigen::RowVectorXcd cv = ss.c.row(0).cast<cd>() * v;
  std::vector<cd> res(static_cast<std::size_t>(n)), pol(static_cast<std::size_t>(n));
  std::vector<double> pm(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    res[static_cast<std::size_t>(i)] = cv(i) * w(i);
    pol[static_cast<std::size_t>(i)] = lam(i);
    pm[static_cast<std::size_t>(i)] = std::abs(lam(i)) / two_pi;
  }
  const double dterm = ss.d(0, 1);
  auto h = [&](double f) {
    const cd s(0.0, two_pi * f);
    cd sum = dterm;
    for (std::size_t i = 0; i < res.size(); ++i) sum += res[i] / (s - pol[i]);
    return std::abs(sum);
  };
  std::sort(pm.begin(), pm.end());
  for (double f : {0.0, pm.front(), pm.back()}) {
    const double direct = std::abs(tf.response(f));
    if (!(std::fabs(h(f) - direct) <= 1e-10 * direct + 1e-300)) return tf.bandwidth_hz();
  }
  const double lo = std::max(1e-6, pm.front() * 1e-3);
  const double hi = std::max(pm.back() * 1e3, lo * 10.0);
  const int per_decade = 50;
  const int steps = static_cast<int>(std::ceil(std::log10(hi / lo) * per_decade));
  std::vector<double> f(static_cast<std::size_t>(steps) + 1), g(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) {
    f[i] = lo * std::pow(10.0, static_cast<double>(i) / per_decade);
    g[i] = h(f[i]);
  }
  double ref = h(0.0);
  std::size_t start = 0;
  const auto peak_it = std::max_element(g.begin(), g.end());
  if (!(ref > 1e-9 * *peak_it)) {
    start = static_cast<std::size_t>(peak_it - g.begin());
    ref = *peak_it;
  }
  const double target = ref / std::sqrt(2.0);
  for (std::size_t i = start + 1; i < f.size(); ++i)
    if (g[i] < target) {
      double a = std::log(f[i - 1]), b = std::log(f[i]);
      for (int it = 0; it < 200 && b - a > 1e-15 * std::max(1.0, std::fabs(b)); ++it) {
        const double m = 0.5 * (a + b);
        (h(std::exp(m)) >= target ? a : b) = m;
      }
      return std::exp(0.5 * (a + b));
    }
  return tf.bandwidth_hz();  // throws the solver's own message
}

// ---- one trial --------------------------------------------------------------------------------

class Evaluator {
 public:
  Evaluator(const Design& d, bool netlist) : design_(d), work_(d), params_(collect(d)), netlist_(netlist) {
    for (std::size_t i = 0; i < params_.size(); ++i) index_[static_cast<std::size_t>(params_[i].slot)] = static_cast<int>(i);
  }
  std::size_t size() const { return params_.size(); }
  const std::vector<Param>& params() const { return params_; }

  Figures operator()(const double* x) { return netlist_ ? netlist(x) : closed(x); }

 private:
  double value(Slot s, double nominal, const double* x) const {
    const int i = index_[static_cast<std::size_t>(s)];
    return i < 0 ? nominal : perturbed(params_[static_cast<std::size_t>(i)], x[i]);
  }

  // Eqs. 1.2-1.9 inline: the fast path for designs without stages.
  Figures closed(const double* x) const {
    const Design& d = design_;
    const Part& p = d.part;
    const double s0 = value(Slot::s0, p.sensitivity_v_per_dps, x);
    const double v0 = value(Slot::v0, p.null_v, x);
    const double r1 = value(Slot::rsen1, p.rsen1.value, x);
    const double r2 = value(Slot::rsen2, p.rsen2.value, x);
    const double rout = value(Slot::rout, p.rout.value, x);
    const double cmid = value(Slot::cmid, d.cmid.value, x);
    const double cout = value(Slot::cout, d.cout.value, x);
    double rout_eff = rout;
    if (d.rext) {
      const double rext = value(Slot::rext, d.rext->value, x);
      rout_eff = rout * rext / (rout + rext);
    }
    const double k = rout_eff / rout;
    const double s = s0 * k;
    double dv = 0.0;
    if (d.rnull) {
      const double rn = value(Slot::rnull, d.rnull->value, x);
      dv = d.rnull_to == NullRail::gnd ? p.vref_v * rout_eff / rn : -(p.supply_v - p.vref_v) * rout_eff / rn;
    }
    const double null = p.vref_v + (v0 - p.vref_v) * k + dv;
    const double fmid = 1.0 / (two_pi * (r1 * r2 / (r1 + r2)) * cmid);
    const double fout = 1.0 / (two_pi * rout_eff * cout);
    const double a2 = fmid * fmid, b2 = fout * fout, sum = a2 + b2;
    const double bw = std::sqrt(2.0 * a2 * b2 / (sum + std::sqrt(sum * sum + 4.0 * a2 * b2)));
    return {s, null, bw, fmid, (p.output_min_v - null) / s, (p.output_max_v - null) / s};
  }

  Figures netlist(const double* x) {
    Part& p = work_.part;
    const Part& p0 = design_.part;
    p.sensitivity_v_per_dps = value(Slot::s0, p0.sensitivity_v_per_dps, x);
    p.null_v = value(Slot::v0, p0.null_v, x);
    p.rsen1.value = value(Slot::rsen1, p0.rsen1.value, x);
    p.rsen2.value = value(Slot::rsen2, p0.rsen2.value, x);
    p.rout.value = value(Slot::rout, p0.rout.value, x);
    work_.cmid.value = value(Slot::cmid, design_.cmid.value, x);
    work_.cout.value = value(Slot::cout, design_.cout.value, x);
    if (work_.rext) work_.rext->value = value(Slot::rext, design_.rext->value, x);
    if (work_.rnull) work_.rnull->value = value(Slot::rnull, design_.rnull->value, x);
    for (std::size_t i = 0; i < params_.size(); ++i)
      if (params_[i].slot == Slot::stage) work_.stages[params_[i].stage].value = perturbed(params_[i], x[i]);
    const StateSpace ss = chain_state_space(work_);
    const Eigen::VectorXd y0 = dc_output(ss, 0.0), y1 = dc_output(ss, 1.0);
    Figures out;
    out[0] = y1(0) - y0(0);
    out[1] = y0(0);
    out[2] = fast_bandwidth_hz(ss);
    const double rsen = p.rsen1.value * p.rsen2.value / (p.rsen1.value + p.rsen2.value);
    out[3] = 1.0 / (two_pi * rsen * work_.cmid.value);  // Eq. 1.5
    const double null_ro = y0(1), sens_ro = y1(1) - y0(1);
    out[4] = (p.output_min_v - null_ro) / sens_ro;  // Eq. 1.9, at RATEOUT
    out[5] = (p.output_max_v - null_ro) / sens_ro;
    if (sens_ro < 0.0) std::swap(out[4], out[5]);
    return out;
  }

  const Design& design_;
  Design work_;
  std::vector<Param> params_;
  bool netlist_;
  std::array<int, 10> index_{-1, -1, -1, -1, -1, -1, -1, -1, -1, -1};
};

// Eq. 7.15: the closed form serves designs without stages whose output is RATEOUT.
bool use_netlist(const Design& d, bool force) { return force || !d.stages.empty() || d.output != "rateout"; }

// ---- parallel trials --------------------------------------------------------------------------

// Run fn(evaluator, trial, figures) for every trial, in blocks of fixed size taken by the
// workers from a shared counter; per-block work is sequential, so anything accumulated per
// block is the same on any thread count.
template <class BlockFn>
void for_blocks(std::vector<Evaluator>& evs, long long nblocks, BlockFn&& fn) {
  std::atomic<long long> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::mutex m;
  auto work = [&](std::size_t tid) {
    try {
      for (long long b = next++; b < nblocks && !stop; b = next++) fn(evs[tid], tid, b);
    } catch (...) {
      std::lock_guard<std::mutex> lock(m);
      if (!error) error = std::current_exception();
      stop = true;
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < evs.size(); ++t) pool.emplace_back(work, t);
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

// Order statistics of one figure found by repeated histogram passes over regenerated trials
// (for runs too large to store): each target narrows its interval to the bin holding its rank
// until the bin is small enough to collect and sort.
struct RankTarget {
  std::size_t figure = 0;
  long long rank = 0;
  double lo = 0.0, hi = 0.0;  // interval [lo, hi) holding the rank
  long long below = 0;  // trials below lo
  bool resolved = false;
  double value = 0.0;
  std::vector<double> edges;
  double scale = 0.0;  // bins per unit of the figure, for the first guess of a bin
};

}  // namespace

const std::array<const char*, tolerance_figure_count>& tolerance_figure_names() {
  static const std::array<const char*, tolerance_figure_count> names = {
      "sensitivity_v_per_dps", "null_v", "bandwidth_hz", "f_mid_hz", "range_min_dps", "range_max_dps"};
  return names;
}

std::size_t tolerance_figure_index(const std::string& name) {
  const auto& n = tolerance_figure_names();
  for (std::size_t i = 0; i < n.size(); ++i)
    if (name == n[i]) return i;
  std::string list;
  for (const char* s : n) list += (list.empty() ? "" : ", ") + std::string(s);
  throw InputError("unknown figure \"" + name + "\" (allowed: " + list + ")");
}

std::vector<ToleranceParameter> tolerance_parameters(const Design& design) {
  std::vector<ToleranceParameter> out;
  for (const Param& q : collect(design)) out.push_back(q.p);
  return out;
}

std::array<double, tolerance_figure_count> tolerance_figures(const Design& design, const std::vector<double>& x,
                                                             bool force_netlist) {
  Evaluator ev(design, use_netlist(design, force_netlist));
  if (x.size() != ev.size())
    throw InputError(fmt::format("tolerance_figures: expected {} deviations, got {}", ev.size(), x.size()));
  return ev(x.data());
}

ToleranceResult run_tolerance(const Design& design, const ToleranceOptions& o) {
  if (o.trials < 1 || o.trials > max_tolerance_trials)
    throw InputError(fmt::format("trials must be in [1, {}], got {}", max_tolerance_trials, o.trials));
  for (const auto& s : o.specs) {
    if (s.figure >= nf) throw InputError("spec: figure index out of range");
    if (!(s.lo <= s.hi)) throw InputError(fmt::format("spec on {}: LO must not exceed HI", tolerance_figure_names()[s.figure]));
  }
  const bool netlist = use_netlist(design, o.force_netlist);
  const long long n = o.trials;
  const long long nblocks = (n + block_trials - 1) / block_trials;
  unsigned threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<long long>({static_cast<long long>(threads), nblocks, 256}));
  std::vector<Evaluator> evs;
  evs.reserve(threads);
  for (unsigned t = 0; t < threads; ++t) evs.emplace_back(design, netlist);
  const std::size_t k = evs[0].size();

  ToleranceResult r;
  r.trials = n;
  r.seed = o.seed;
  r.threads = threads;
  r.method = netlist ? "netlist" : "closed_form";
  for (const Param& q : evs[0].params()) r.parameters.push_back(q.p);
  if (k == 0) r.warnings.push_back("no component or part figure has a tolerance: every trial is the nominal design");

  const std::vector<double> zero(k, 0.0);
  const Figures nominal = evs[0](zero.data());

  // Pass 1: moments, extremes and spec counts per block; values kept when the run is small.
  const bool store = n <= o.max_stored_trials || o.keep_values;
  std::vector<std::vector<double>> values(store ? nf : 0, std::vector<double>(store ? static_cast<std::size_t>(n) : 0));
  const std::size_t ns = o.specs.size();
  std::vector<Moments> blocks(static_cast<std::size_t>(nblocks));
  std::vector<long long> pass_all(static_cast<std::size_t>(nblocks), 0), pass_spec(static_cast<std::size_t>(nblocks) * ns, 0);
  for_blocks(evs, nblocks, [&](Evaluator& ev, std::size_t, long long b) {
    std::vector<double> x(k);
    Moments mo;
    const long long t0 = b * block_trials, t1 = std::min(n, t0 + block_trials);
    for (long long t = t0; t < t1; ++t) {
      draw(o.seed, t, x.data(), k);
      const Figures fg = ev(x.data());
      for (std::size_t f = 0; f < nf; ++f)
        if (!std::isfinite(fg[f]))
          throw NumericalError(fmt::format("tolerance trial {}: {} is not finite", t, tolerance_figure_names()[f]));
      ++mo.n;
      for (std::size_t f = 0; f < nf; ++f) {
        const double d = fg[f] - mo.mean[f];
        mo.mean[f] += d / static_cast<double>(mo.n);
        mo.m2[f] += d * (fg[f] - mo.mean[f]);
        mo.mn[f] = mo.n == 1 ? fg[f] : std::min(mo.mn[f], fg[f]);
        mo.mx[f] = mo.n == 1 ? fg[f] : std::max(mo.mx[f], fg[f]);
        if (store) values[f][static_cast<std::size_t>(t)] = fg[f];
      }
      bool all = true;
      for (std::size_t i = 0; i < ns; ++i) {
        const double v = fg[o.specs[i].figure];
        const bool ok = v >= o.specs[i].lo && v <= o.specs[i].hi;
        all = all && ok;
        if (ok) ++pass_spec[static_cast<std::size_t>(b) * ns + i];
      }
      if (all) ++pass_all[static_cast<std::size_t>(b)];
    }
    blocks[static_cast<std::size_t>(b)] = mo;
  });
  Moments total;
  long long all_count = 0;
  std::vector<long long> spec_count(ns, 0);
  for (long long b = 0; b < nblocks; ++b) {
    merge(total, blocks[static_cast<std::size_t>(b)]);
    all_count += pass_all[static_cast<std::size_t>(b)];
    for (std::size_t i = 0; i < ns; ++i) spec_count[i] += pass_spec[static_cast<std::size_t>(b) * ns + i];
  }
  blocks.clear();
  blocks.shrink_to_fit();

  // Percentiles (Eq. 7.13): linear between the order statistics at h = (n - 1) p.
  const std::array<double, 3> probs = {0.01, 0.50, 0.99};
  std::array<std::array<double, 3>, nf> pct{};
  auto ranks_of = [&](double p) {
    const double h = static_cast<double>(n - 1) * p;
    const long long lo = static_cast<long long>(std::floor(h));
    return std::pair<long long, double>{lo, h - static_cast<double>(lo)};
  };
  if (store) {
    for (std::size_t f = 0; f < nf; ++f) {
      std::vector<double>& v = values[f];
      if (o.keep_values) r.values[f] = v;  // trial order, before nth_element reorders v
      std::vector<long long> want;
      for (double p : probs) {
        const auto [lo, frac] = ranks_of(p);
        want.push_back(lo);
        if (lo + 1 < n) want.push_back(lo + 1);
      }
      std::sort(want.begin(), want.end());
      want.erase(std::unique(want.begin(), want.end()), want.end());
      std::vector<double> os(want.size());
      auto first = v.begin();
      for (std::size_t i = 0; i < want.size(); ++i) {
        auto nth = v.begin() + want[i];
        std::nth_element(first, nth, v.end());
        os[i] = *nth;
        first = nth + 1;
      }
      auto stat = [&](long long rank) { return os[static_cast<std::size_t>(std::find(want.begin(), want.end(), rank) - want.begin())]; };
      for (std::size_t j = 0; j < probs.size(); ++j) {
        const auto [lo, frac] = ranks_of(probs[j]);
        const double a = stat(lo);
        pct[f][j] = lo + 1 < n ? a + frac * (stat(lo + 1) - a) : a;
      }
    }
    values.clear();
  } else {
    std::vector<RankTarget> targets;
    for (std::size_t f = 0; f < nf; ++f)
      for (double p : probs) {
        const auto [lo, frac] = ranks_of(p);
        for (long long rank : {lo, std::min(lo + 1, n - 1)}) {
          RankTarget t;
          t.figure = f;
          t.rank = rank;
          t.lo = total.mn[f];
          t.hi = std::nextafter(total.mx[f], INFINITY);
          if (total.mn[f] == total.mx[f]) {
            t.resolved = true;
            t.value = total.mn[f];
          }
          targets.push_back(t);
        }
      }
    constexpr int bins = 4096;
    constexpr long long collect_limit = 1 << 20;
    for (int round = 0; round < 64; ++round) {
      std::vector<std::size_t> active;
      for (std::size_t i = 0; i < targets.size(); ++i)
        if (!targets[i].resolved) active.push_back(i);
      if (active.empty()) break;
      for (std::size_t i : active) {
        RankTarget& t = targets[i];
        t.edges.resize(bins + 1);
        for (int e = 0; e <= bins; ++e) t.edges[static_cast<std::size_t>(e)] = t.lo + (t.hi - t.lo) * e / bins;
        t.edges[bins] = t.hi;
        t.scale = bins / (t.hi - t.lo);
      }
      // Histogram pass: integer counts per thread, summed (order-independent).
      std::vector<std::vector<long long>> hist(threads * active.size(), std::vector<long long>(bins, 0));
      for_blocks(evs, nblocks, [&](Evaluator& ev, std::size_t tid, long long b) {
        std::vector<double> x(k);
        const long long t0 = b * block_trials, t1 = std::min(n, t0 + block_trials);
        for (long long tr = t0; tr < t1; ++tr) {
          draw(o.seed, tr, x.data(), k);
          const Figures fg = ev(x.data());
          for (std::size_t a = 0; a < active.size(); ++a) {
            const RankTarget& t = targets[active[a]];
            const double v = fg[t.figure];
            if (!(v >= t.lo && v < t.hi)) continue;
            // The edges define the bins; the scaled index is only a first guess.
            long long bin = std::clamp<long long>(static_cast<long long>((v - t.lo) * t.scale), 0, bins - 1);
            while (bin > 0 && v < t.edges[static_cast<std::size_t>(bin)]) --bin;
            while (bin < bins - 1 && v >= t.edges[static_cast<std::size_t>(bin) + 1]) ++bin;
            ++hist[tid * active.size() + a][static_cast<std::size_t>(bin)];
          }
        }
      });
      std::vector<std::size_t> collect_now;
      for (std::size_t a = 0; a < active.size(); ++a) {
        RankTarget& t = targets[active[a]];
        std::vector<long long> h(bins, 0);
        for (unsigned th = 0; th < threads; ++th)
          for (int bi = 0; bi < bins; ++bi) h[static_cast<std::size_t>(bi)] += hist[th * active.size() + a][static_cast<std::size_t>(bi)];
        long long cum = t.below;
        int bin = bins - 1;
        for (int bi = 0; bi < bins; ++bi) {
          if (cum + h[static_cast<std::size_t>(bi)] > t.rank) {
            bin = bi;
            break;
          }
          cum += h[static_cast<std::size_t>(bi)];
        }
        const double nlo = t.edges[static_cast<std::size_t>(bin)], nhi = t.edges[static_cast<std::size_t>(bin) + 1];
        const long long count = h[static_cast<std::size_t>(bin)];
        const bool stuck = (nlo == t.lo && nhi == t.hi) || std::nextafter(nlo, INFINITY) >= nhi;
        t.lo = nlo;
        t.hi = nhi;
        t.below = cum;
        if (stuck) {
          t.resolved = true;
          t.value = nlo;
        } else if (count <= collect_limit) {
          collect_now.push_back(active[a]);
        }
      }
      if (collect_now.empty()) continue;
      // Collect pass: the values inside each small bin, sorted (order-independent).
      std::vector<std::vector<double>> got(threads * collect_now.size());
      for_blocks(evs, nblocks, [&](Evaluator& ev, std::size_t tid, long long b) {
        std::vector<double> x(k);
        const long long t0 = b * block_trials, t1 = std::min(n, t0 + block_trials);
        for (long long tr = t0; tr < t1; ++tr) {
          draw(o.seed, tr, x.data(), k);
          const Figures fg = ev(x.data());
          for (std::size_t c = 0; c < collect_now.size(); ++c) {
            const RankTarget& t = targets[collect_now[c]];
            const double v = fg[t.figure];
            if (v >= t.lo && v < t.hi) got[tid * collect_now.size() + c].push_back(v);
          }
        }
      });
      for (std::size_t c = 0; c < collect_now.size(); ++c) {
        std::vector<double> all;
        for (unsigned th = 0; th < threads; ++th) {
          auto& g = got[th * collect_now.size() + c];
          all.insert(all.end(), g.begin(), g.end());
        }
        std::sort(all.begin(), all.end());
        RankTarget& t = targets[collect_now[c]];
        const long long idx = t.rank - t.below;
        if (idx < 0 || idx >= static_cast<long long>(all.size()))
          throw NumericalError("tolerance: percentile search lost its rank (trials not reproducible)");
        t.value = all[static_cast<std::size_t>(idx)];
        t.resolved = true;
      }
    }
    std::size_t ti = 0;
    for (std::size_t f = 0; f < nf; ++f)
      for (std::size_t j = 0; j < probs.size(); ++j) {
        const auto [lo, frac] = ranks_of(probs[j]);
        const double a = targets[ti].value, b = targets[ti + 1].value;
        pct[f][j] = lo + 1 < n ? a + frac * (b - a) : a;
        ti += 2;
      }
  }

  // Worst-case corners (Eq. 7.14).
  Figures wlo = nominal, whi = nominal;
  if (k <= 12) {
    r.corner_method = "all_corners";
    // The corners run on the workers too; min and max do not depend on the order.
    const long long corners = 1LL << k, per_block = 64;
    const long long cblocks = (corners + per_block - 1) / per_block;
    std::vector<Figures> blo(static_cast<std::size_t>(cblocks), nominal), bhi(static_cast<std::size_t>(cblocks), nominal);
    for_blocks(evs, cblocks, [&](Evaluator& ev, std::size_t, long long b) {
      std::vector<double> x(k);
      for (long long c = b * per_block; c < std::min(corners, (b + 1) * per_block); ++c) {
        for (std::size_t i = 0; i < k; ++i) x[i] = (c >> i) & 1 ? 1.0 : -1.0;
        const Figures fg = ev(x.data());
        for (std::size_t f = 0; f < nf; ++f) {
          blo[static_cast<std::size_t>(b)][f] = std::min(blo[static_cast<std::size_t>(b)][f], fg[f]);
          bhi[static_cast<std::size_t>(b)][f] = std::max(bhi[static_cast<std::size_t>(b)][f], fg[f]);
        }
      }
    });
    for (long long b = 0; b < cblocks; ++b)
      for (std::size_t f = 0; f < nf; ++f) {
        wlo[f] = std::min(wlo[f], blo[static_cast<std::size_t>(b)][f]);
        whi[f] = std::max(whi[f], bhi[static_cast<std::size_t>(b)][f]);
      }
    r.corners = corners;
  } else {
    r.corner_method = "per_figure_extremes";
    std::vector<std::array<double, nf>> slope(k);
    std::vector<double> x(k, 0.0);
    for (std::size_t i = 0; i < k; ++i) {
      x[i] = 0.5;
      const Figures up = evs[0](x.data());
      x[i] = -0.5;
      const Figures dn = evs[0](x.data());
      x[i] = 0.0;
      for (std::size_t f = 0; f < nf; ++f) slope[i][f] = up[f] - dn[f];
      r.corners += 2;
    }
    for (std::size_t f = 0; f < nf; ++f)
      for (double dir : {-1.0, 1.0}) {
        for (std::size_t i = 0; i < k; ++i) x[i] = slope[i][f] == 0.0 ? 0.0 : (slope[i][f] > 0.0 ? dir : -dir);
        const Figures fg = evs[0](x.data());
        ++r.corners;
        for (std::size_t g = 0; g < nf; ++g) {
          wlo[g] = std::min(wlo[g], fg[g]);
          whi[g] = std::max(whi[g], fg[g]);
        }
      }
  }

  for (std::size_t f = 0; f < nf; ++f) {
    FigureStatistics& s = r.figures[f];
    s.nominal = nominal[f];
    s.mean = total.mean[f];
    s.std = n > 1 ? std::sqrt(total.m2[f] / static_cast<double>(n - 1)) : 0.0;
    s.p01 = pct[f][0];
    s.p50 = pct[f][1];
    s.p99 = pct[f][2];
    s.min = total.mn[f];
    s.max = total.mx[f];
    s.worst_low = std::min(wlo[f], s.min);
    s.worst_high = std::max(whi[f], s.max);
  }
  if (ns > 0) {
    r.yield_percent = 100.0 * static_cast<double>(all_count) / static_cast<double>(n);
    for (long long c : spec_count) r.spec_yield_percent.push_back(100.0 * static_cast<double>(c) / static_cast<double>(n));
  }
  return r;
}

}  // namespace gyrochain
