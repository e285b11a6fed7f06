// The design span and the range parts of a synthesis: the span with its margins and spreads
// (Eq. 9.10), REXT for the span and the rated range (Eq. 9.11, 1.16) and RNULL for the null (Eq. 9.12).
#include "synthesis_steps.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>

#include "gyrochain/closed_form.hpp"
#include "gyrochain/design_limits.hpp"
#include "gyrochain/designer.hpp"
#include "gyrochain/error.hpp"
#include "widest_value.hpp"

namespace gyrochain::detail::synthesis {

namespace {

// The requested side whose design side (Eq. 9.10) is `reach_dps`: the inverse of the widening.
double requested_for(const Requirements& req, const Margins& mg, double reach_dps) {
  const Part& p = req.part;
  const double t_s = p.sensitivity_tolerance + 2.0 * req.resistor_tolerance;
  return std::max(0.0, (reach_dps - p.null_tolerance_v / p.sensitivity_v_per_dps - mg.null_dps) /
                           ((1.0 + mg.range) * (1.0 + t_s)));
}

// The widest symmetric request the part allows (Eq. 9.10 inverted; Eq. 9.11): the smallest of the
// rate limit, the span RATEOUT's swing holds at ROUT' = ROUT/4, and the rated range x 4 less the
// margin, rounded inward.
double widest_request(const Requirements& req, const Margins& mg) {
  const Part& p = req.part;
  const double window_v = p.output_max_v - p.output_min_v;
  const double by_rate = requested_for(req, mg, p.rate_limit_dps);
  const double by_swing = requested_for(req, mg, 0.5 * window_v * 4.0 / p.sensitivity_v_per_dps);
  const double by_rating = rated_range_dps(p, min_rout_eff_ohm(p.internal("ROUT").value)) / (1.0 + mg.range);  // Eq. 1.16
  return detail::round_in(std::min({by_rate, by_swing, by_rating}));
}

}  // namespace

// Eq. 9.10: each side of the range with its margin, widened for the sensitivity's spread (the
// part's S0, plus two resistor tolerances for ROUT || REXT and the divider) and the null's spread in
// rate (V_NULL0 tolerance / S0), both at their extremes.
Span design_span(const Requirements& req, const Margins& mg) {
  const Part& p = req.part;
  const double t_s = p.sensitivity_tolerance + 2.0 * req.resistor_tolerance;
  const double null_dps = p.null_tolerance_v / p.sensitivity_v_per_dps;
  const double null_all = null_dps + mg.null_dps;
  auto widen = [&](double w) { return w * (1.0 + mg.range) * (1.0 + t_s) + (w < 0 ? -null_all : null_all); };
  return Span{std::min(0.0, widen(req.range_min_dps)), std::max(0.0, widen(req.range_max_dps))};
}

// Eq. 9.11: REXT chosen so that both the design span fits RATEOUT's swing (Eq. 7.7) and the part's
// rated range x ROUT/ROUT' (Eq. 1.16) covers the requested range with its margin; none when both
// hold at ROUT' = ROUT. REXT is rounded down in the series (a smaller REXT widens both) and at most
// the largest value a design file takes; refused past the part's rate limit or its 4x limit (Eq. 1.11).
void choose_rext(Design& d, const Requirements& req, const Span& span, const Margins& mg,
                 std::vector<DesignChoice>& out) {
  const Part& p = d.part;
  const double window_v = p.output_max_v - p.output_min_v;
  const double reach = std::max(-span.min_dps, span.max_dps);
  const double asked_reach = std::max(-req.range_min_dps, req.range_max_dps) * (1.0 + mg.range);
  const std::string key = -req.range_min_dps > req.range_max_dps ? "range_min_dps" : "range_max_dps";
  const std::string asked = fmt::format("{:g} to {:+g} deg/s", req.range_min_dps, req.range_max_dps);
  if (reach > p.rate_limit_dps)
    throw InputError(key, fmt::format("{} needs {:.4g} deg/s with the margin and the sensitivity and null spreads "
                                      "(Eq. 9.10), beyond the {}'s {:g} deg/s rate limit; the part's range limit is +/-{:g} deg/s "
                                      "(the widest request its limits hold with the margin and spreads; the yield and "
                                      "the other requirements are checked on the range asked)",
                                      asked, reach, p.model, p.rate_limit_dps, widest_request(req, mg)));
  const double rout = p.internal("ROUT").value;
  const double need_v = p.sensitivity_v_per_dps * span.width();
  const double rout_swing = need_v <= window_v ? rout : window_v * rout / need_v;  // Eq. 7.7
  const double rout_rated = asked_reach <= p.range_dps ? rout : rout * p.range_dps / asked_reach;  // Eq. 1.16
  const bool by_rating = rout_rated < rout_swing;
  if (!(rout_swing < rout) && !(rout_rated < rout)) {
    out.push_back({ChoicePart::rext, "none",
                   fmt::format("S0 x {:g} deg/s = {:.4g} V fits RATEOUT's {:.4g} V swing, and {:.4g} deg/s is within "
                               "the {}'s rated +/-{:g} deg/s (Eq. 9.11)",
                               span.width(), need_v, window_v, asked_reach, p.model, p.range_dps)});
    return;
  }
  const double rout_eff = std::min(rout_swing, rout_rated);
  const double limit = min_rout_eff_ohm(rout);
  if (rout_eff < limit * (1.0 - 1e-9))
    throw InputError(key, fmt::format("{} needs ROUT' below {} ({}), past the part's 4x range limit ROUT/4 = {} "
                                      "(Eq. 1.11); the part's range limit is +/-{:g} deg/s (the widest request its limits hold with the "
                                      "margin and spreads; the yield and the other requirements are checked on the "
                                      "range asked)",
                                      asked, ohms(rout_eff),
                                      by_rating ? "for the rated range x ROUT/ROUT' to cover it, Eq. 1.16"
                                                : "for RATEOUT's swing to hold it, Eq. 7.7",
                                      ohms(limit), widest_request(req, mg)));
  const double exact = rext_for_rout_eff_ohm(rout, rout_eff);
  const ESeries s = req.resistor_series;
  // At most 100 MOhm, the top of REXT's usual range (designs/README.md, "Usual values"; well inside
  // the 1 TOhm a design file takes): a needed ROUT' a hair below ROUT gave an exact REXT of
  // 4.99 TOhm, written and then refused by the loader. A smaller REXT only widens the range.
  const double largest = std::min(eseries_bracket(100e6, s).below, max_component_ohm);
  double rext = std::min(eseries_bracket(exact, s).below, largest);
  if (rout_parallel_ohm(rout, rext) < limit) rext = eseries_bracket(exact, s).above;
  d.rext = component(rext, req.resistor_tolerance, "gyrochain design, Eq. 9.11");
  // Where the margin came from: the requirements' margin_percent, or that widened by the yield
  // retry (Eq. 9.17, +5 % a try), which a 0 % request otherwise reads as its own.
  const double asked_margin = req.range_margin_percent / 100.0;
  const std::string margin =
      mg.range > asked_margin + 1e-12
          ? fmt::format("the request with a {:.3g} % margin: {:g} % asked, widened by the yield retry, Eq. 9.17",
                        100.0 * mg.range, req.range_margin_percent)
          : mg.range > 0.0 ? fmt::format("the request with its {:g} % margin", req.range_margin_percent)
                           : std::string("the request, no margin asked");
  const std::string why =
      by_rating ? fmt::format("{:.4g} deg/s ({}) needs the {}'s rated +/-{:g} deg/s x "
                              "ROUT/ROUT' >= {:.4g}, so ROUT' <= {} (Eq. 1.16)",
                              asked_reach, margin, p.model, p.range_dps, asked_reach / p.range_dps, ohms(rout_eff))
                : fmt::format("{:g} deg/s at RATEOUT needs ROUT' <= {} (Eq. 7.7)", span.width(), ohms(rout_eff));
  out.push_back({ChoicePart::rext, fmt::format("{} {} {:g} %", ohms(rext), to_string(s), req.resistor_tolerance * 100.0),
                 fmt::format("{}; exact REXT {}, rounded down{}", why, ohms(exact),
                             rext < eseries_bracket(exact, s).below ? ", at most 100 Mohm (REXT's usual range)" : "")});
}

// Eq. 9.12: RNULL (Eq. 7.6) that puts RATEOUT at v_target at zero rate, nearest in the series.
void choose_rnull(Design& d, const Requirements& req, double v_target, std::vector<DesignChoice>& out) {
  const Part& p = d.part;
  const double rout_eff = rout_eff_ohm(d);
  const double v_u = chain_null_v(p.vref_v, p.null_v, rout_eff / p.internal("ROUT").value, 0.0);
  const double dv = v_target - v_u;
  if (std::abs(dv) < 0.005 * (p.output_max_v - p.output_min_v)) {
    out.push_back({ChoicePart::rnull, "none",
                   fmt::format("the unadjusted null {:.4g} V is within 0.5 % of the swing of the wanted {:.4g} V "
                               "(Eq. 9.12)", v_u, v_target)});
    return;
  }
  const NullTrim t = rnull_for_shift(p, rout_eff, dv);
  const double r = eseries_nearest(*t.rnull_ohm, req.resistor_series);
  d.rnull = component(r, req.resistor_tolerance, "gyrochain design, Eq. 9.12");
  d.rnull_to = t.rail;
  out.push_back({ChoicePart::rnull, fmt::format("{} {} {:g} % to {}", ohms(r), to_string(req.resistor_series),
                                      req.resistor_tolerance * 100.0, to_string(t.rail)),
                 fmt::format("moves the null at RATEOUT from {:.4g} V to {:.4g} V (Eq. 7.6; exact {})", v_u,
                             v_target, ohms(*t.rnull_ohm))});
}

}  // namespace gyrochain::detail::synthesis
