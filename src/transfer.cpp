// Netlist transfer functions, sweeps and the chain summary (docs/theory.md section 2).
#include "gyrochain/transfer.hpp"

#include "gyrochain/chain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <fmt/core.h>

#include "gyrochain/circuit_error.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/netlist.hpp"
#include "gyrochain/noise.hpp"
#include "gyrochain/units.hpp"
#include "bandwidth_search.hpp"
#include "hessenberg_response.hpp"
#include "lyapunov.hpp"

namespace gyrochain {

using cd = std::complex<double>;

namespace detail {

std::optional<ModalForm> modal_form(const StateSpace& ss, Eigen::Index output, ModalSolve solve) {
  const Eigen::Index n = ss.order();
  if (n == 0) return std::nullopt;
  Eigen::EigenSolver<Eigen::MatrixXd> es(ss.a, true);
  if (es.info() != Eigen::Success) return std::nullopt;
  const Eigen::MatrixXcd v = es.eigenvectors();
  ModalForm f;
  f.d = ss.d(output, 1);
  Eigen::VectorXcd wb;
  if (solve == ModalSolve::inverse) {
    Eigen::FullPivLU<Eigen::MatrixXcd> lu(v);
    if (!lu.isInvertible()) return std::nullopt;
    const Eigen::MatrixXcd w = lu.inverse();
    // Condition number of the eigenvector matrix in the 1-norm; a defective A (repeated poles)
    // makes it huge and the modal form inaccurate.
    auto norm1 = [](const Eigen::MatrixXcd& m) { return m.cwiseAbs().colwise().sum().maxCoeff(); };
    f.condition = norm1(v) * norm1(w);
    wb = w * ss.b.col(1).cast<cd>();
  } else {
    f.condition = std::numeric_limits<double>::infinity();
    wb = v.partialPivLu().solve(ss.b.col(1).cast<cd>());
  }
  const Eigen::RowVectorXcd cv = ss.c.row(output).cast<cd>() * v;
  for (Eigen::Index i = 0; i < n; ++i) {
    f.poles.push_back(es.eigenvalues()(i));
    f.residues.push_back(cv(i) * wb(i));
  }
  return f;
}

// Deep in the stop band the terms cancel to a small H; the bound then fails, and Transfer's
// direct solve, which does not cancel, takes over (Eq. 2.9a).
bool ModalForm::sum(double f_hz, cd& h, cd* dh) const {
  constexpr double modal_tolerance = 1e-13;
  const cd s(0.0, two_pi * f_hz);
  h = d;
  cd dh_sum = 0.0;
  auto l1 = [](cd z) { return std::fabs(z.real()) + std::fabs(z.imag()); };  // |z| <= l1 <= sqrt(2)|z|
  double h_terms = l1(h), dh_terms = 0.0;
  for (std::size_t i = 0; i < poles.size(); ++i) {
    const cd e = s - poles[i];
    const double inv = 1.0 / std::norm(e);  // 1/e = conj(e)/|e|^2, without __divdc3's rescaling
    const cd q(e.real() * inv, -e.imag() * inv);
    const cd term = residues[i] * q;
    h += term;
    dh_sum -= term * q;
    h_terms += l1(term);
    dh_terms += l1(term * q);
  }
  const double bound = std::numeric_limits<double>::epsilon() * condition;
  if (dh) *dh = dh_sum;
  return bound * h_terms <= modal_tolerance * std::abs(h) &&
         (!dh || bound * dh_terms <= modal_tolerance * std::abs(dh_sum));
}

double ModalForm::gain_bound() const {
  double bound = std::fabs(d);
  for (std::size_t i = 0; i < poles.size(); ++i)
    bound += poles[i].real() < 0.0 ? std::abs(residues[i]) / -poles[i].real() : std::numeric_limits<double>::infinity();
  return bound;
}

double ModalForm::slope_bound_per_hz() const {
  double slope = 0.0;
  for (std::size_t i = 0; i < poles.size(); ++i)
    slope += poles[i].real() < 0.0 ? two_pi * std::abs(residues[i]) / (std::abs(poles[i]) * -poles[i].real())
                                   : std::numeric_limits<double>::infinity();
  return slope;
}

std::vector<double> ModalForm::pole_magnitudes_hz() const {
  std::vector<double> pm;
  pm.reserve(poles.size());
  for (const cd& p : poles) pm.push_back(std::abs(p) / two_pi);
  std::sort(pm.begin(), pm.end());
  return pm;
}

}  // namespace detail

namespace {
// The modal form when A's eigenvectors are well conditioned enough to evaluate it (Eq. 2.9), else
// null: every evaluation then solves directly (Eq. 2.9a).
const detail::ModalForm* trusted(const std::optional<detail::ModalForm>& m) {
  return m && !(m->condition > 1e6) ? &*m : nullptr;
}
}  // namespace

Transfer::Transfer(StateSpace ss, Eigen::Index output) : ss_(std::move(ss)), out_(output) {
  if (output < 0 || output >= ss_.c.rows())
    throw InputError("transfer: output index " + std::to_string(output) + " out of range");
  if (ss_.order() == 0) return;
  hessenberg_ = detail::hessenberg_form(ss_.a, ss_.b.col(1), ss_.c.row(out_));
  // Eq. 2.9 where A's eigenvectors are well conditioned; else every evaluation solves directly.
  // The form is kept either way: its eigenvalues are the poles (one decomposition of A serves both).
  modal_ = detail::modal_form(ss_, out_, detail::ModalSolve::inverse);
}

// Eq. 2.9a: (sI - A) x = B solved on the Hessenberg form, with the derivative from a second solve.
void Transfer::solve_direct(double f_hz, cd& h, cd* dh) const {
  if (ss_.order() == 0) {
    h = ss_.d(out_, 1);
    if (dh) *dh = 0.0;
    return;
  }
  detail::hessenberg_response(hessenberg_, cd(0.0, two_pi * f_hz), h, dh);
  h += ss_.d(out_, 1);
}

void Transfer::response_and_derivative(double f_hz, cd& h, cd& dh) const {
  if (const detail::ModalForm* m = trusted(modal_); m && m->sum(f_hz, h, &dh)) return;
  solve_direct(f_hz, h, &dh);
}

cd Transfer::response(double f_hz) const {
  cd h;
  if (const detail::ModalForm* m = trusted(modal_); m && m->sum(f_hz, h, nullptr)) return h;
  solve_direct(f_hz, h, nullptr);
  return h;
}

double Transfer::dc_gain() const {
  return dc_output(ss_, 1.0)(out_) - dc_output(ss_, 0.0)(out_);
}

std::vector<cd> Transfer::poles() const {
  if (ss_.order() == 0) return {};
  std::vector<cd> p;
  if (modal_) {
    p = modal_->poles;  // A's eigenvalues, in the order EigenSolver gives them
  } else {
    const Eigen::EigenSolver<Eigen::MatrixXd> es(ss_.a, false);  // the modal form's decomposition failed
    p.assign(es.eigenvalues().begin(), es.eigenvalues().end());
  }
  std::sort(p.begin(), p.end(), [](cd x, cd y) { return std::abs(x) < std::abs(y); });
  return p;
}

std::vector<double> Transfer::pole_magnitudes_hz() const {
  std::vector<double> out;
  for (const cd& p : poles()) out.push_back(std::abs(p) / two_pi);
  return out;
}

GainReference Transfer::gain_reference() const {
  const auto [lo, hi] = detail::bandwidth_search_limits(pole_magnitudes_hz());
  auto gain = [this](double f_hz) { return std::abs(response(f_hz)); };
  const detail::GainReference r = detail::gain_reference(detail::gain_grid(lo, hi, gain), gain);
  return {r.gain, r.frequency_hz};
}

double Transfer::bandwidth_hz() const {
  const auto [lo, hi] = detail::bandwidth_search_limits(pole_magnitudes_hz());
  // |H(jw)| <= |D| + sum |r_i|/|Re p_i| (Eq. 2.9) bounds the grid's peak, so that a DC-referenced
  // search stops at the crossing instead of sweeping the whole grid: the same points up to it, the
  // same result (bandwidth_search.hpp). Its slope bound skips the grid points below the crossing
  // that it shows above the -3 dB level, as the Monte Carlo's search does: the same crossing, the
  // same bits. Infinite (no shortcut) without a trusted modal form or with a pole off the left
  // half-plane.
  const detail::ModalForm* m = trusted(modal_);
  constexpr double none = std::numeric_limits<double>::infinity();
  const double bound = m ? m->gain_bound() : none, slope = m ? m->slope_bound_per_hz() : none;
  if (const auto f = detail::minus_3db_hz(lo, hi, [this](double f_hz) { return std::abs(response(f_hz)); }, bound, slope))
    return *f;
  throw NumericalError(fmt::format("no -3 dB point below {:g} Hz: the response does not roll off", hi));
}

double Transfer::group_delay_s(double f_hz) const {
  cd h, dh;
  response_and_derivative(f_hz, h, dh);
  return -(dh / h).real();
}

std::optional<double> Transfer::noise_bandwidth_hz() const {
  const Eigen::Index n = ss_.order();
  if (n == 0) return std::nullopt;
  const double h0 = gain_reference().gain_v_per_dps;
  if (!(h0 > 0.0)) return std::nullopt;
  if (std::fabs(ss_.d(out_, 1)) > 1e-12 * h0) return std::nullopt;
  for (const cd& p : poles())
    if (!(p.real() < 0.0)) return std::nullopt;
  // A P + P A^T + b b^T = 0 (Eq. 2.8b: Bartels-Stewart, O(n^3); the Kronecker form was O(n^6)).
  const Eigen::MatrixXd pm = detail::lyapunov_gramian(ss_.a, ss_.b.col(1));
  const double two_sided = (ss_.c.row(out_) * pm * ss_.c.row(out_).transpose())(0);
  return two_sided / 2.0 / (h0 * h0);  // Eq. 2.8: one-sided, normalised to the reference gain (Eq. 2.7a)
}

namespace {

void check_sweep_limits(double from_hz, double to_hz, long points) {
  if (points < 1) throw InputError("points", "must be >= 1, got " + std::to_string(points));
  if (!(from_hz > 0.0) || !std::isfinite(from_hz))
    throw InputError("from_hz", "must be > 0 Hz, got " + format_shortest(from_hz));
  if (!(to_hz > 0.0) || !std::isfinite(to_hz))
    throw InputError("to_hz", "must be > 0 Hz, got " + format_shortest(to_hz));
  if (to_hz < from_hz)
    throw InputError("from_hz", "must not exceed to_hz (" + format_shortest(from_hz) + " Hz > " +
                                    format_shortest(to_hz) + " Hz)");
  if (points == 1 && to_hz != from_hz) throw InputError("points", "1 point needs from_hz equal to to_hz");
}

// ln of the ratio between neighbouring frequencies of the log-spaced grid.
double log_step(double from_hz, double to_hz, long points) {
  return points > 1 ? std::log(to_hz / from_hz) / static_cast<double>(points - 1) : 0.0;
}

// The finest log step the phase is unwrapped over (ln of the frequency ratio: 20 per decade, as
// continuous_phase_deg): a coarser sweep unwraps through frequencies in between, since a step
// across poles can turn the phase by more than 180 degrees (2 points from 0.1 Hz to 1 kHz on the
// ADC design gave +130.4 deg at 1 kHz for -229.6).
constexpr double max_unwrap_log_step = 2.302585092994046 / 20.0;

double unwrap_deg(double phase_deg, double prev_deg) { return phase_deg - 360.0 * std::round((phase_deg - prev_deg) / 360.0); }

// Point i of the log-spaced grid; the phase is unwrapped against the previous point's (for the
// first point, the phase continuous from 0 Hz), through the frequencies in between when the step
// is coarser than max_unwrap_log_step.
ResponsePoint sweep_point(const Transfer& tf, double from_hz, double to_hz, long points, double ratio, long i,
                          double prev_phase_deg) {
  const double f = i == points - 1 ? to_hz : from_hz * std::exp(ratio * static_cast<double>(i));
  std::complex<double> h, dh;
  tf.response_and_derivative(f, h, dh);
  const double mag = std::abs(h);
  ResponsePoint pt{f, mag, 20.0 * std::log10(mag), to_deg(std::arg(h)), -(dh / h).real()};
  if (i > 0 && ratio > max_unwrap_log_step) {
    const double f_prev = from_hz * std::exp(ratio * static_cast<double>(i - 1));
    const long steps = static_cast<long>(std::ceil(std::log(f / f_prev) / max_unwrap_log_step));
    const double sub = std::log(f / f_prev) / static_cast<double>(steps);
    for (long k = 1; k < steps; ++k)
      prev_phase_deg = unwrap_deg(to_deg(std::arg(tf.response(f_prev * std::exp(sub * static_cast<double>(k))))),
                                  prev_phase_deg);
  }
  pt.phase_deg = unwrap_deg(pt.phase_deg, prev_phase_deg);
  return pt;
}

}  // namespace

std::vector<ResponsePoint> sweep(const Transfer& tf, double from_hz, double to_hz, long points) {
  check_sweep_limits(from_hz, to_hz, points);
  const double ratio = log_step(from_hz, to_hz, points);
  std::vector<ResponsePoint> out;
  out.reserve(static_cast<std::size_t>(points));
  double prev = continuous_phase_deg(tf, from_hz);
  for (long i = 0; i < points; ++i) {
    out.push_back(sweep_point(tf, from_hz, to_hz, points, ratio, i, prev));
    prev = out.back().phase_deg;
  }
  return out;
}

void sweep_blocks(const Transfer& tf, double from_hz, double to_hz, long points, SweepSink sink, void* context,
                  std::size_t block) {
  check_sweep_limits(from_hz, to_hz, points);
  block = std::clamp<std::size_t>(block, 1, 1 << 20);
  const double ratio = log_step(from_hz, to_hz, points);
  std::vector<ResponsePoint> buf(std::min<std::size_t>(block, static_cast<std::size_t>(points)));
  double prev = continuous_phase_deg(tf, from_hz);
  for (long begin = 0; begin < points; begin += static_cast<long>(block)) {
    const long end = std::min<long>(points, begin + static_cast<long>(block));
    for (long i = begin; i < end; ++i) {
      buf[static_cast<std::size_t>(i - begin)] = sweep_point(tf, from_hz, to_hz, points, ratio, i, prev);
      prev = buf[static_cast<std::size_t>(i - begin)].phase_deg;
    }
    sink(context, buf.data(), static_cast<std::size_t>(end - begin));
  }
}

StateSpace chain_state_space(const Design& design) { return chain_state_space(design, {}); }

StateSpace chain_state_space(const Design& design, const std::vector<std::string>& more_outputs) {
  const std::string where = design.file.empty() ? design.name : design.file;
  std::vector<std::string> outputs = {design.output, "rateout"};
  outputs.insert(outputs.end(), more_outputs.begin(), more_outputs.end());
  StateSpace ss;
  try {
    ss = state_space(build_netlist(design), outputs);
  } catch (const CircuitError& e) {
    throw CircuitError(e.location().in_file(where), e.detail());
  } catch (const NumericalError& e) {
    throw NumericalError(e.location().in_file(where), e.detail());
  } catch (const InputError& e) {  // the netlist's size (Eq. 3.9)
    throw InputError(e.location().in_file(where), e.detail());
  }
  // Every analysis of a design starts from its DC steady state (the null, the simulation's
  // initial state), so a node with no DC path is refused here, with the file's name (Eq. 3.7).
  if (!ss.no_dc_path.empty()) throw CircuitError(Location{.file = where}, ss.no_dc_path);
  return ss;
}


ChainSummary summarize(const Chain& chain) {
  const Design& design = chain.design();
  const ClosedForm cf = closed_form(design);
  const Eigen::VectorXd& y0 = chain.dc_output_at_rest();
  const Eigen::VectorXd& y1 = chain.dc_output_at_unit_rate();
  ChainSummary s;
  s.null_v = y0(0);
  s.sensitivity_v_per_dps = y1(0) - y0(0);
  s.rout_eff_ohm = cf.rout_eff_ohm;
  s.f_mid_hz = cf.f_mid_hz;
  s.f_out_hz = cf.f_out_hz;
  s.warnings = unusual_values(design);  // a unit slip is legal but worth a warning
  const Transfer& tf = chain.transfer();
  for (const cd& p : tf.poles())
    if (!(p.real() < 0.0))
      s.warnings.push_back(fmt::format("unstable: pole at {:.6g}{:+.6g}j rad/s", p.real(), p.imag()));
  s.bandwidth_hz = tf.bandwidth_hz();
  s.poles_hz = tf.pole_magnitudes_hz();
  const Part& p = design.part;
  s.range = chain_range(chain);  // Eq. 8.2: every limited node, RATEOUT included
  s.range_min_dps = s.range.min_dps;
  s.range_max_dps = s.range.max_dps;
  s.rated = rated_range(design, s.range);  // Eq. 1.16
  s.self_test = self_test_at(design.part, design.output, s.sensitivity_v_per_dps);  // Eq. 1.14
  s.gain_reference = tf.gain_reference();
  s.noise_bandwidth_hz = tf.noise_bandwidth_hz();
  if (s.noise_bandwidth_hz)
    s.noise_rms_dps = white_noise_rms_dps(p.noise_density_dps_per_rthz, *s.noise_bandwidth_hz);
  else
    s.warnings.push_back("noise bandwidth undefined: the response does not roll off to zero");

  if (!chain.external_mid_capacitor()) {
    // Eq. 1.12: the internal pole is fixed; only a COUT pole close to it needs a word.
    if (s.f_mid_hz < 10.0 * s.f_out_hz)
      s.warnings.push_back(fmt::format(
          "f_out ({:.4g} Hz) is within 10x of the part's bandwidth limit ({:.4g} Hz, modelled as an internal "
          "pole, theory Eq. 1.12): a larger COUT lowers f_out",
          s.f_out_hz, s.f_mid_hz));
  } else if (s.f_mid_hz < s.f_out_hz)
    s.warnings.push_back(fmt::format(
        "f_mid ({:.4g} Hz) is below f_out ({:.4g} Hz): the CMID pole, not COUT, sets the bandwidth and "
        "costs phase in the rate band; a smaller CMID raises it",
        s.f_mid_hz, s.f_out_hz));
  else if (s.f_mid_hz < 10.0 * s.f_out_hz)
    s.warnings.push_back(fmt::format(
        "f_mid ({:.4g} Hz) is within 10x of f_out ({:.4g} Hz): the CMID pole costs phase in the rate "
        "band; a smaller CMID raises it",
        s.f_mid_hz, s.f_out_hz));
  const double mult = p.internal("ROUT").value / s.rout_eff_ohm;
  if (s.rout_eff_ohm < min_rout_eff_ohm(p.internal("ROUT").value))  // Eq. 1.11
    s.warnings.push_back(fmt::format(
        "range multiplier {:.3g}x (ROUT' = {}) is beyond 4x: internal headroom limits the linear range",
        mult, format_engineering(s.rout_eff_ohm, Unit::ohm)));
  // The swing (output or ADC span), not the usable range: that one is capped at the limit (Eq. 1.16).
  const double reach = std::max(std::fabs(s.range_min_dps), std::fabs(s.range_max_dps));
  if (reach > p.rate_limit_dps)
    s.warnings.push_back(fmt::format(
        "the swing reaches {:.4g} deg/s, beyond the part's linear limit of {:.4g} deg/s: the output past the limit "
        "is no linear reading, and the usable range stops there",
        reach, p.rate_limit_dps));
  s.warnings.insert(s.warnings.end(), s.range.warnings.begin(), s.range.warnings.end());
  return s;
}

}  // namespace gyrochain
