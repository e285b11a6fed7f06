// Design from requirements: the design span, REXT, the RATEOUT null, the ADC interface, the
// anti-alias filter and COUT, snapped to preferred values and verified on the whole netlist
// (docs/theory.md Eq. 9.10-9.17).
#include "gyrochain/synthesis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include <fmt/core.h>

#include "gyrochain/chain_range.hpp"
#include "gyrochain/closed_form.hpp"
#include "gyrochain/designer.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/transfer.hpp"
#include "gyrochain/units.hpp"

namespace gyrochain {

namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;
constexpr double opamp_gain = 1e5;    // the op-amp of every added stage: A0 = 1e5 ...
constexpr double opamp_gbw_hz = 1e6;  // ... and GBW = 1 MHz (a general-purpose part, not ideal)
constexpr double adc_fill = 0.98;     // Eq. 9.13: the design span fills this share of the ADC span
constexpr double base_resistor_ohm = 10e3;  // the divider's and the filter's starting resistor
constexpr int max_attempts = 5;       // Eq. 9.17: bounded retries on a low yield

std::string ohms(double v) { return format_engineering(v, Unit::ohm, 3); }
std::string farads(double v) { return format_engineering(v, Unit::farad, 3); }

// How much wider than asked the design aims (Eq. 9.10, 9.16), grown on each retry (Eq. 9.17).
struct Margins {
  double range = 0.0;      // relative, per side
  double bandwidth = 0.0;  // relative, above bandwidth_min_hz
};

// The design span D (Eq. 9.10).
struct Span {
  double min_dps = 0.0, max_dps = 0.0;
  double width() const { return max_dps - min_dps; }
  double centre() const { return 0.5 * (min_dps + max_dps); }
};

// Eq. 9.10: each side of the range with its margin, widened for the sensitivity's spread (the
// part's S0, plus two resistor tolerances for ROUT || REXT and the divider) and the null's spread in
// rate (V_NULL0 tolerance / S0), both at their extremes.
Span design_span(const Requirements& req, const Margins& mg) {
  const Part& p = req.part;
  const double t_s = p.sensitivity_tolerance + 2.0 * req.resistor_tolerance;
  const double null_dps = p.null_tolerance_v / p.sensitivity_v_per_dps;
  auto widen = [&](double w) { return w * (1.0 + mg.range) * (1.0 + t_s) + (w < 0 ? -null_dps : null_dps); };
  return Span{std::min(0.0, widen(req.range_min_dps)), std::max(0.0, widen(req.range_max_dps))};
}

// The requested side whose design side (Eq. 9.10) is `reach_dps`: the inverse of the widening.
double requested_for(const Requirements& req, const Margins& mg, double reach_dps) {
  const Part& p = req.part;
  const double t_s = p.sensitivity_tolerance + 2.0 * req.resistor_tolerance;
  return std::max(0.0, (reach_dps - p.null_tolerance_v / p.sensitivity_v_per_dps) / ((1.0 + mg.range) * (1.0 + t_s)));
}

Component component(double value, double tolerance, const std::string& source) {
  Component c;
  c.value = value;
  c.tolerance = tolerance;
  c.source = source;
  return c;
}

StageElement element(StageKind kind, const std::string& name, std::vector<std::string> nodes, double value,
                     double tolerance) {
  StageElement e;
  e.kind = kind;
  e.name = name;
  e.nodes = std::move(nodes);
  e.value = value;
  e.tolerance = tolerance;
  return e;
}

StageElement opamp(const std::string& name, const std::string& in_p, const std::string& in_n, const std::string& out) {
  StageElement e = element(StageKind::opamp, name, {in_p, in_n, out}, 0.0, 0.0);
  e.gain = opamp_gain;
  e.gbw_hz = opamp_gbw_hz;
  return e;
}

// The part, CMID and the ADC: what every candidate starts from.
Design base_design(const Requirements& req) {
  Design d;
  d.name = req.name;
  d.description = "Synthesized by gyrochain design from " + (req.file.empty() ? req.name : req.file) +
                  (req.description.empty() ? "" : ": " + req.description);
  d.part = req.part;  // at the requirement's VRATIO already (Eq. 1.13)
  d.vratio_v = req.vratio_v;
  // A part without a CMID pin (the ADXRS6xx) has its internal pole instead (Eq. 1.12).
  d.cmid = req.part.has_pin("CMID") ? component(100e-9, req.capacitor_tolerance, "100 nF, the datasheet's CMID")
                             : internal_cmid(req.part);
  d.cout = component(22e-9, req.capacitor_tolerance, "placeholder");
  d.output = "adc";
  d.simulation.adc = req.adc;
  return d;
}

// Eq. 9.11: no REXT when S0 |D| fits RATEOUT's swing, else ROUT' by Eq. 7.7 and REXT rounded down
// in the series; refused past the part's rate limit or its 4x limit (Eq. 1.11).
void choose_rext(Design& d, const Requirements& req, const Span& span, const Margins& mg,
                 std::vector<DesignChoice>& out) {
  const Part& p = d.part;
  const double window_v = p.output_max_v - p.output_min_v;
  const double reach = std::max(-span.min_dps, span.max_dps);
  const std::string key = -span.min_dps > span.max_dps ? "range_min_dps" : "range_max_dps";
  const std::string asked = fmt::format("{:g} to {:+g} deg/s", req.range_min_dps, req.range_max_dps);
  if (reach > p.rate_limit_dps) {
    const double w = requested_for(req, mg, p.rate_limit_dps);
    throw InputError(key, fmt::format("{} needs {:.4g} deg/s with the margin and the sensitivity and null spreads "
                                      "(Eq. 9.10), beyond the {}'s {:g} deg/s rate limit (widest possible "
                                      "+/-{:.4g} deg/s)",
                                      asked, reach, p.model, p.rate_limit_dps, w));
  }
  const double need_v = p.sensitivity_v_per_dps * span.width();
  if (need_v <= window_v) {
    out.push_back({"REXT", "none", fmt::format("S0 x {:g} deg/s = {:.4g} V fits RATEOUT's {:.4g} V swing (Eq. 9.11)",
                                               span.width(), need_v, window_v)});
    return;
  }
  const double rout = p.rout.value;
  const double rout_eff = window_v * rout / need_v;  // Eq. 7.7
  const double limit = min_rout_eff_ohm(rout);
  if (rout_eff < limit)
    throw InputError(key, fmt::format("{} needs ROUT' below {}, past the part's 4x range limit ROUT/4 = {} "
                                      "(Eq. 1.11; widest possible +/-{:.4g} deg/s)",
                                      asked, ohms(rout_eff), ohms(limit),
                                      requested_for(req, mg, 0.5 * window_v * 4.0 / p.sensitivity_v_per_dps)));
  const double exact = rext_for_rout_eff_ohm(rout, rout_eff);
  double rext = eseries_bracket(exact, req.resistor_series).below;
  if (rout_parallel_ohm(rout, rext) < limit) rext = eseries_bracket(exact, req.resistor_series).above;
  d.rext = component(rext, req.resistor_tolerance, "gyrochain design, Eq. 9.11");
  out.push_back({"REXT", fmt::format("{} {} {:g} %", ohms(rext), to_string(req.resistor_series),
                                     req.resistor_tolerance * 100.0),
                 fmt::format("{:g} deg/s at RATEOUT needs ROUT' <= {} (Eq. 7.7); exact REXT {}, rounded down",
                             span.width(), ohms(rout_eff), ohms(exact))});
}

// The ADC interface plan (Eq. 9.13): gain k and level shift from the buffer into the ADC, and the
// RATEOUT voltage at the span's centre.
struct AdcPlan {
  double k = 1.0;
  double shift_v = 0.0;
  double rateout_centre_v = 0.0;
};

AdcPlan plan_adc(const Part& p, const AdcSpec& adc, double s_v_per_dps, const Span& span) {
  const double a_c = 0.5 * (adc.min_v + adc.max_v);
  const double half = 0.5 * s_v_per_dps * span.width();
  const double lo = p.output_min_v + half, hi = p.output_max_v - half;  // feasible RATEOUT centres
  const double k_fill = adc_fill * (adc.max_v - adc.min_v) / (s_v_per_dps * span.width());
  auto plan_at = [&](double v_rc) {
    AdcPlan a;
    a.rateout_centre_v = v_rc;
    a.k = std::min({1.0, k_fill, a_c / v_rc});
    a.shift_v = a_c - a.k * v_rc;
    if (a.k >= 1.0 && a.shift_v > 1e-3) a.k = std::min(k_fill, 1.0 - 1e-3);  // a shift needs a divider
    a.shift_v = std::max(0.0, a_c - a.k * v_rc);
    return a;
  };
  // A: RATEOUT centred in its swing (Eq. 7.5); B: RATEOUT moved so that no shift is needed.
  const AdcPlan a = plan_at(0.5 * (p.output_min_v + p.output_max_v));
  const AdcPlan b = plan_at(std::clamp(a_c / std::min(k_fill, 1.0), lo, hi));
  return a.k >= 0.98 * b.k ? a : b;
}

// Eq. 9.12: RNULL (Eq. 7.6) that puts RATEOUT at v_target at zero rate, nearest in the series.
void choose_rnull(Design& d, const Requirements& req, double v_target, std::vector<DesignChoice>& out) {
  const Part& p = d.part;
  const double rout_eff = d.rext ? rout_parallel_ohm(p.rout.value, d.rext->value) : p.rout.value;
  const double v_u = chain_null_v(p.vref_v, p.null_v, rout_eff / p.rout.value, 0.0);
  const double dv = v_target - v_u;
  if (std::abs(dv) < 0.005 * (p.output_max_v - p.output_min_v)) {
    out.push_back({"RNULL", "none",
                   fmt::format("the unadjusted null {:.4g} V is within 0.5 % of the swing of the wanted {:.4g} V "
                               "(Eq. 9.12)", v_u, v_target)});
    return;
  }
  const NullTrim t = rnull_for_shift(p, rout_eff, dv);
  const double r = eseries_nearest(*t.rnull_ohm, req.resistor_series);
  d.rnull = component(r, req.resistor_tolerance, "gyrochain design, Eq. 9.12");
  d.rnull_to = t.rail;
  out.push_back({"RNULL", fmt::format("{} {} {:g} % to {}", ohms(r), to_string(req.resistor_series),
                                      req.resistor_tolerance * 100.0, to_string(t.rail)),
                 fmt::format("moves the null at RATEOUT from {:.4g} V to {:.4g} V (Eq. 7.6; exact {})", v_u,
                             v_target, ohms(*t.rnull_ohm))});
}

// Eq. 9.13: R1 from the buffer, R2 to ground, R3 to the supply for V_adc = k V_buf + shift.
// Returns the node the buffer drives ("adc" when there is no network).
std::string add_adc_network(Design& d, const Requirements& req, const AdcPlan& plan, double v_buf_centre,
                            double span_v, std::vector<DesignChoice>& out) {
  if (plan.k >= 1.0) {
    out.push_back({"ADC interface", "buffer straight into the ADC",
                   fmt::format("the design span uses {:.1f} % of the ADC span at gain 1; a divider cannot give more "
                               "(Eq. 9.13)", 100.0 * span_v / (req.adc.max_v - req.adc.min_v))});
    return "adc";
  }
  const double g1 = 1.0 / base_resistor_ohm;
  const double gt = g1 / plan.k;
  const double g3 = plan.shift_v > 1e-3 ? plan.shift_v * gt / d.part.supply_v : 0.0;
  const double g2 = gt - g1 - g3;
  const ESeries s = req.resistor_series;
  const double tol = req.resistor_tolerance;
  d.stages.push_back(element(StageKind::resistor, "RDIV1", {"buf", "adc"}, base_resistor_ohm, tol));
  // Rounding R2 up raises the gain: round it down (and R3 up) so that the span stays inside the ADC.
  if (g2 > 1e-12) d.stages.push_back(element(StageKind::resistor, "RDIV2", {"adc", "gnd"}, eseries_bracket(1.0 / g2, s).below, tol));
  if (g3 > 0.0) d.stages.push_back(element(StageKind::resistor, "RSHIFT", {"adc", "vs"}, eseries_nearest(1.0 / g3, s), tol));
  double gt_real = g1;
  double shift = 0.0;
  for (const auto& e : d.stages) {
    if (e.name == "RDIV2") gt_real += 1.0 / e.value;
    if (e.name == "RSHIFT") {
      gt_real += 1.0 / e.value;
      shift = d.part.supply_v / e.value;
    }
  }
  const double k = g1 / gt_real;
  shift /= gt_real;
  out.push_back({"ADC interface",
                 fmt::format("divider RDIV1 {}{}{}: gain {:.4g}{}", ohms(base_resistor_ohm),
                             g2 > 1e-12 ? ", RDIV2 " + ohms(d.stages[d.stages.size() - (g3 > 0 ? 2 : 1)].value) : "",
                             g3 > 0 ? ", RSHIFT " + ohms(d.stages.back().value) + " to the supply" : "", k,
                             shift > 0 ? fmt::format(", shift {:+.4g} V", shift) : ""),
                 fmt::format("maps the design span onto {:.1f} % of the ADC's {:g}-{:g} V, centred (Eq. 9.13); "
                             "buffer centre {:.4g} V -> ADC {:.4g} V",
                             100.0 * k * span_v / (req.adc.max_v - req.adc.min_v),
                             req.adc.min_v, req.adc.max_v, v_buf_centre, k * v_buf_centre + shift)});
  return "buf";
}

// Eq. 9.14-9.15: the anti-alias stage from RATEOUT to the buffer's output `drive`.
// order 1: RC then a follower; order 2: unity-gain Sallen-Key, Butterworth (Q = 1/sqrt 2) with the
// capacitors from the series and the resistors solved for Q and the cutoff.
void add_filter(Design& d, const Requirements& req, int order, double fc_hz, const std::string& drive) {
  const ESeries rs = req.resistor_series, cs = req.capacitor_series;
  const double rt = req.resistor_tolerance, ct = req.capacitor_tolerance;
  const double w0 = two_pi * fc_hz;
  if (order == 1) {
    const double c = eseries_nearest(1.0 / (w0 * base_resistor_ohm), cs);
    const double r = eseries_nearest(1.0 / (w0 * c), rs);
    d.stages.push_back(element(StageKind::resistor, "RAA", {"rateout", "aa"}, r, rt));
    d.stages.push_back(element(StageKind::capacitor, "CAA", {"aa", "gnd"}, c, ct));
    d.stages.push_back(opamp("UBUF", "aa", drive, drive));
    return;
  }
  const double q = 1.0 / std::sqrt(2.0);
  const double c2 = eseries_nearest(1.0 / (w0 * base_resistor_ohm * std::sqrt(2.0)), cs);
  double c1 = eseries_bracket(2.0 * c2, cs).above;  // C1/C2 >= 4 Q^2 = 2 is needed for a real solution
  const double n = c1 / c2;
  // Q (1 + m) = sqrt(n m), m = R2/R1: Q^2 m^2 + (2 Q^2 - n) m + Q^2 = 0 (Eq. 9.15), the root near 1.
  const double bq = 2.0 * q * q - n;
  const double disc = std::max(0.0, bq * bq - 4.0 * q * q * q * q);
  const double m = (-bq - std::sqrt(disc)) / (2.0 * q * q);
  const double r1 = std::sqrt(1.0 / (w0 * w0 * c1 * c2 * m));
  const double r1s = eseries_nearest(r1, rs), r2s = eseries_nearest(r1 * m, rs);
  d.stages.push_back(element(StageKind::resistor, "RAA1", {"rateout", "aa1"}, r1s, rt));
  d.stages.push_back(element(StageKind::resistor, "RAA2", {"aa1", "aa"}, r2s, rt));
  d.stages.push_back(element(StageKind::capacitor, "CAA1", {"aa1", drive}, c1, ct));
  d.stages.push_back(element(StageKind::capacitor, "CAA2", {"aa", "gnd"}, c2, ct));
  d.stages.push_back(opamp("UAA", "aa", drive, drive));
}

double attenuation_db(const Design& d, double f_hz) {
  const Transfer tf(chain_state_space(d), 0);
  return -20.0 * std::log10(std::abs(tf.response(f_hz)) / std::abs(tf.dc_gain()));
}

// Does the chain keep its phase lag from DC at the requirement's frequency within the limit
// (Eq. 9.4, the same figure check_requirements reports)? True without a phase requirement.
bool phase_ok(const Design& d, const Requirements& req) {
  if (!req.phase_limit_deg || !req.phase_frequency_hz) return true;
  const Transfer tf(chain_state_space(d), 0);
  return std::fabs(phase_from_dc_deg(tf, *req.phase_frequency_hz)) <= *req.phase_limit_deg;
}

// Eq. 9.16: COUT for the bandwidth target on the whole chain, the series value on the side that
// keeps the bandwidth at or above the target (and at or below the maximum). nullopt when the
// target cannot be reached.
struct CoutPick {
  double cout_f = 0.0, bandwidth_hz = 0.0, exact_f = 0.0;
};
std::optional<CoutPick> pick_cout(const Design& d, const Requirements& req, double target_hz) {
  CoutDesign c;
  try {
    c = design_cout(d, target_hz, req.capacitor_series);
  } catch (const InputError&) {
    return std::nullopt;
  }
  // The larger part whose bandwidth still reaches the target; failing that, the minimum.
  for (const double floor_hz : {target_hz, req.bandwidth_min_hz}) {
    std::optional<CoutPick> best;
    for (const auto& k : c.candidates) {
      if (k.series != to_string(req.capacitor_series)) continue;
      if (k.bandwidth_hz < floor_hz || (req.bandwidth_max_hz && k.bandwidth_hz > *req.bandwidth_max_hz)) continue;
      if (!best || k.cout_f > best->cout_f) best = CoutPick{k.cout_f, k.bandwidth_hz, c.cout_exact_f};
    }
    if (best) return best;
  }
  return std::nullopt;
}

// One filter candidate: the design with filter and COUT in place and its attenuation at fs/2.
struct FilterPick {
  Design design;
  int order = 0;
  double fc_hz = 0.0, attenuation_db = 0.0;
  CoutPick cout;
};

// COUT (exact, F) that gives the chain the target bandwidth: secant steps on (ln C, ln f3) from the
// output-pole guess (Eq. 7.3 to 1e-4 in ln f3: enough to compare cutoffs; the part is Eq. 9.16).
std::optional<double> cout_for(const Design& d, double target_hz) {
  const double rout_eff = d.rext ? rout_parallel_ohm(d.part.rout.value, d.rext->value) : d.part.rout.value;
  double x0 = std::log(1.0 / (two_pi * rout_eff * target_hz)), x1 = x0 - 0.3;
  auto r = [&](double x) { return std::log(chain_bandwidth_hz(d, std::exp(x)) / target_hz); };
  double r0 = 0.0, r1 = 0.0;
  try {
    r0 = r(x0);
    r1 = r(x1);
    for (int i = 0; i < 30 && std::abs(r1) > 1e-4; ++i) {
      if (r1 == r0) return std::nullopt;
      const double x2 = x1 - r1 * (x1 - x0) / (r1 - r0);
      x0 = x1;
      r0 = r1;
      x1 = std::clamp(x2, x1 - 3.0, x1 + 3.0);
      r1 = r(x1);
    }
  } catch (const Error&) {
    return std::nullopt;
  }
  if (std::abs(r1) > 1e-4 || std::exp(x1) < 1e-15) return std::nullopt;  // not reachable
  return std::exp(x1);
}

// Attenuation at fs/2 (dB) of the chain with the filter at fc_hz and COUT for the target, or
// -infinity when the target cannot be reached with that filter.
double attenuation_at(const Design& start, const Requirements& req, int order, double fc_hz, double bw_target_hz,
                      const std::string& drive, double fs_hz) {
  Design d = start;
  add_filter(d, req, order, fc_hz, drive);
  const auto c = cout_for(d, bw_target_hz);
  if (!c) return -std::numeric_limits<double>::infinity();
  d.cout.value = *c;
  if (!phase_ok(d, req)) return -std::numeric_limits<double>::infinity();
  return attenuation_db(d, 0.5 * fs_hz);
}

// Eq. 9.14: the cutoff with the most attenuation at fs/2 (among those that keep the phase limit, if
// any): 13 log-spaced values from 1.2 B_min to
// 2 fs, then a golden-section search between the best one's neighbours; COUT snapped by Eq. 9.16.
std::optional<FilterPick> best_filter(const Design& start, const Requirements& req, int order, double bw_target_hz,
                                      const std::string& drive, double fs_hz) {
  const double f_lo = 1.2 * req.bandwidth_min_hz, f_hi = 2.0 * fs_hz;
  constexpr int points = 12;
  auto freq = [&](double u) { return f_lo * std::pow(f_hi / f_lo, u / points); };
  auto att = [&](double u) { return attenuation_at(start, req, order, freq(u), bw_target_hz, drive, fs_hz); };
  int best_i = -1;
  double best_a = -std::numeric_limits<double>::infinity();
  for (int i = 0; i <= points; ++i) {
    const double a = att(i);
    if (a > best_a) {
      best_a = a;
      best_i = i;
    }
  }
  if (best_i < 0) return std::nullopt;
  double a = std::max(0, best_i - 1), b = std::min(points, best_i + 1);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), e = a + g * (b - a), fc = att(c), fe = att(e);
  for (int i = 0; i < 6; ++i) {
    if (fc > fe) {
      b = e, e = c, fe = fc, c = b - g * (b - a), fc = att(c);
    } else {
      a = c, c = e, fc = fe, e = a + g * (b - a), fe = att(e);
    }
  }
  double u = best_i;
  if (std::max(fc, fe) > best_a) u = fc > fe ? c : e;
  FilterPick pick;
  pick.design = start;
  pick.order = order;
  pick.fc_hz = freq(u);
  add_filter(pick.design, req, order, pick.fc_hz, drive);
  const auto k = pick_cout(pick.design, req, bw_target_hz);
  if (!k) return std::nullopt;
  pick.cout = *k;
  pick.design.cout.value = k->cout_f;
  pick.attenuation_db = attenuation_db(pick.design, 0.5 * fs_hz);
  return pick;
}

// Eq. 9.14: first order when it gives the rejection, else second; else refuse naming both
// requirements and the sample rate that would work.
FilterPick choose_filter(const Design& start, const Requirements& req, double bw_target_hz, const std::string& drive) {
  const double fs = req.adc.sample_rate_hz;
  std::optional<FilterPick> best;
  for (int order = 1; order <= 2; ++order) {
    auto f = best_filter(start, req, order, bw_target_hz, drive, fs);
    if (f && f->attenuation_db >= req.alias_rejection_db) return *f;
    if (f && (!best || f->attenuation_db > best->attenuation_db)) best = f;
  }
  if (!best)
    throw InputError("bandwidth_min_hz", fmt::format("{:g} Hz cannot be reached by the chain with an anti-alias "
                                                     "filter above it", req.bandwidth_min_hz));
  // What would work: raise fs until the second-order design meets the rejection (Eq. 9.14), then
  // halve the step in log fs four times for the lowest such rate.
  std::string alternative = "no sample rate up to 1000 x fs helps";
  double f_fail = fs, deficit = req.alias_rejection_db - best->attenuation_db;
  for (int i = 0; i < 8; ++i) {
    const double f2 = f_fail * std::pow(10.0, std::max(0.05, deficit / 80.0));
    if (f2 > 1000.0 * fs) break;
    auto g = best_filter(start, req, 2, bw_target_hz, drive, f2);
    if (!g || g->attenuation_db < req.alias_rejection_db) {
      if (g) deficit = req.alias_rejection_db - g->attenuation_db;
      f_fail = f2;
      continue;
    }
    double f_pass = f2;
    for (int j = 0; j < 4; ++j) {
      const double mid = std::sqrt(f_fail * f_pass);
      auto h = best_filter(start, req, 2, bw_target_hz, drive, mid);
      if (h && h->attenuation_db >= req.alias_rejection_db) {
        f_pass = mid;
        g = h;
      } else {
        f_fail = mid;
      }
    }
    alternative = fmt::format("a sample rate of {:.0f} Hz would give {:.1f} dB", std::ceil(f_pass), g->attenuation_db);
    break;
  }
  throw InputError("alias_rejection_db",
                   fmt::format("{:g} dB at fs/2 = {:g} Hz with bandwidth_min_hz {:g} Hz: even a second-order filter "
                               "gives at most {:.1f} dB; {}",
                               req.alias_rejection_db, 0.5 * fs, req.bandwidth_min_hz, best->attenuation_db,
                               alternative));
}

std::string filter_text(const FilterPick& f) {
  std::string parts;
  for (const auto& e : f.design.stages)
    if (e.name.rfind("RAA", 0) == 0 || e.name.rfind("CAA", 0) == 0)
      parts += (parts.empty() ? "" : ", ") + e.name + " " +
               (e.kind == StageKind::capacitor ? farads(e.value) : ohms(e.value));
  return fmt::format("{} ({})", f.order == 1 ? "first-order RC + follower" : "second-order unity-gain Sallen-Key",
                     parts);
}

// One pass of Eq. 9.10-9.16 with the given margins.
Synthesis synthesize_once(const Requirements& req, const Margins& mg) {
  Synthesis s;
  Design d = base_design(req);
  const Span span = design_span(req, mg);
  choose_rext(d, req, span, mg, s.choices);
  const Part& p = d.part;
  const double rout_eff = d.rext ? rout_parallel_ohm(p.rout.value, d.rext->value) : p.rout.value;
  const double s_rate = scaled_sensitivity_v_per_dps(p.sensitivity_v_per_dps, rout_eff / p.rout.value);
  const AdcPlan plan = plan_adc(p, req.adc, s_rate, span);
  choose_rnull(d, req, plan.rateout_centre_v - s_rate * span.centre(), s.choices);
  const std::string drive = add_adc_network(d, req, plan, plan.rateout_centre_v, s_rate * span.width(), s.choices);
  const double bw_target = req.bandwidth_min_hz * (1.0 + mg.bandwidth);
  FilterPick f = choose_filter(d, req, bw_target, drive);
  s.choices.push_back({"anti-alias filter", filter_text(f),
                       fmt::format("cutoff {:.4g} Hz gives the most attenuation at fs/2 ({:.2f} dB on the netlist, "
                                   ">= {:g} dB asked) with the chain still >= {:.4g} Hz (Eq. 9.14); op-amp A0 1e5, "
                                   "GBW 1 MHz",
                                   f.fc_hz, f.attenuation_db, req.alias_rejection_db, bw_target)});
  f.design.cout = component(f.cout.cout_f, req.capacitor_tolerance, "gyrochain design, Eq. 9.16");
  s.choices.push_back({"COUT", fmt::format("{} {} {:g} %", farads(f.cout.cout_f), to_string(req.capacitor_series),
                                           req.capacitor_tolerance * 100.0),
                       fmt::format("chain -3 dB {:.4g} Hz at node adc: the larger series value around the exact {} "
                                   "for {:.4g} Hz (Eq. 7.3) that keeps the bandwidth {} (Eq. 9.16)",
                                   f.cout.bandwidth_hz, farads(f.cout.exact_f), bw_target,
                                   f.cout.bandwidth_hz >= bw_target ? fmt::format(">= {:.4g} Hz", bw_target)
                                                                    : fmt::format(">= {:g} Hz", req.bandwidth_min_hz))});
  s.design = std::move(f.design);
  s.check = check_requirements(s.design, req);
  return s;
}

}  // namespace

Synthesis synthesize_design(const Requirements& req) {
  Margins mg{req.range_margin_percent / 100.0, 0.10};
  Synthesis s = synthesize_once(req, mg);
  for (int attempt = 1; attempt < max_attempts && s.check.yield_percent < req.yield_target_percent; ++attempt) {
    // Eq. 9.17: widen the design span and the bandwidth target and try again.
    Margins next{mg.range + 0.05, mg.bandwidth + 0.05};
    Synthesis t;
    try {
      t = synthesize_once(req, next);
      t.warnings.insert(t.warnings.begin(), s.warnings.begin(), s.warnings.end());
    } catch (const InputError&) {
      break;  // the wider design is not feasible: keep the last one and report its yield
    }
    t.warnings.push_back(fmt::format("yield {:.2f} % < {:g} % with range margin {:g} % and bandwidth margin "
                                     "{:g} %: retried wider (Eq. 9.17)",
                                     s.check.yield_percent, req.yield_target_percent, mg.range * 100.0,
                                     mg.bandwidth * 100.0));
    mg = next;
    s = std::move(t);
  }
  if (s.check.yield_percent < req.yield_target_percent)
    s.warnings.push_back(fmt::format("the yield {:.2f} % stays below the {:g} % target", s.check.yield_percent,
                                     req.yield_target_percent));
  // Eq. 1.16: the part's rated range at the chosen ROUT', beside the chain's range at its output.
  s.rated = s.check.rated;  // the check's summary of s.design: no second chain-range solve
  const RatedRange& rated = s.rated;
  const std::string by = rated.multiplier != 1.0 ? fmt::format(" x ROUT/ROUT' {:.4g}", rated.multiplier) : "";
  s.choices.push_back({"rated range", fmt::format("+/-{:.4g} deg/s", rated.rated_dps),
                       fmt::format("the {}'s rated range{}{} (Eq. 1.16); usable {:.4g} to {:+.4g} deg/s at node {}, "
                                   "the smaller of it and the chain's {:.4g} to {:+.4g} deg/s",
                                   s.design.part.model, by, rated.capped ? ", capped at the rate limit" : "",
                                   rated.usable_min_dps, rated.usable_max_dps, s.design.output, rated.swing_min_dps,
                                   rated.swing_max_dps)});
  const std::string w = rated_range_warning(rated, req.range_min_dps, req.range_max_dps);
  if (!w.empty()) s.warnings.push_back(w);
  return s;
}

}  // namespace gyrochain
