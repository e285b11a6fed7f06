// The bias correlation time (bias_correlation.hpp, docs/theory.md Eq. 6.20).
#include "gyrochain/bias_correlation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>
#include <boost/math/distributions/students_t.hpp>
#include <fmt/core.h>

#include "gyrochain/noise.hpp"
#include "extended_real.hpp"

namespace gyrochain {

namespace {

struct Point {
  double tau, avar, weight;
};

// The best non-negative fit of avar = c0/tau + c1 g(tau) + c2 tau/3 for one T_c, g the
// Gauss-Markov Allan variance of unit rms (Eq. 4.8): chi-squared and the coefficients. With
// `with_gm` false, c1 = 0 (the model without the term). Three coefficients: every subset is tried.
struct Fit {
  double chi2 = std::numeric_limits<double>::infinity();
  std::array<double, 3> c{0.0, 0.0, 0.0};
};

Fit best_fit(const std::vector<Point>& pts, double tc, bool with_gm) {
  Fit best;
  // The Gauss-Markov basis at each point, once for the four subsets that hold it.
  std::vector<double> gm(pts.size(), 0.0);
  if (with_gm)
    for (std::size_t i = 0; i < pts.size(); ++i) gm[i] = std::pow(gauss_markov_adev({{1.0, tc}}, pts[i].tau), 2);
  for (int mask = 1; mask < 8; ++mask) {
    if (with_gm != ((mask & 2) != 0)) continue;
    std::vector<int> cols;
    for (int k = 0; k < 3; ++k)
      if (mask & (1 << k)) cols.push_back(k);
    Eigen::MatrixXd a(static_cast<Eigen::Index>(pts.size()), static_cast<Eigen::Index>(cols.size()));
    Eigen::VectorXd y(static_cast<Eigen::Index>(pts.size()));
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double w = std::sqrt(pts[i].weight);
      const double basis[3] = {1.0 / pts[i].tau, gm[i], pts[i].tau / 3.0};
      for (std::size_t j = 0; j < cols.size(); ++j)
        a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = w * basis[cols[j]];
      y(static_cast<Eigen::Index>(i)) = w * pts[i].avar;
    }
    const Eigen::VectorXd c = a.colPivHouseholderQr().solve(y);
    bool feasible = true;
    for (Eigen::Index j = 0; j < c.size(); ++j) feasible = feasible && c(j) > 0.0;
    if (!feasible) continue;
    const double chi2 = (a * c - y).squaredNorm();
    if (chi2 < best.chi2) {
      best.chi2 = chi2;
      best.c = {0.0, 0.0, 0.0};
      for (std::size_t j = 0; j < cols.size(); ++j) best.c[static_cast<std::size_t>(cols[j])] = c(static_cast<Eigen::Index>(j));
    }
  }
  return best;
}

// T_c of least chi-squared on the grid indices [from, to] of `tcs`, refined by a parabola in
// log T_c through the best point and its neighbours when it is inside; NaN when no T_c fits.
double least_chi2_tc(const std::vector<Point>& pts, const std::vector<double>& tcs, std::size_t from, std::size_t to) {
  std::vector<double> chi2(to - from + 1);
  std::size_t best = 0;
  for (std::size_t i = 0; i < chi2.size(); ++i) {
    chi2[i] = best_fit(pts, tcs[from + i], true).chi2;
    if (chi2[i] < chi2[best]) best = i;
  }
  if (!std::isfinite(chi2[best])) return std::nan("");
  if (best == 0 || best + 1 == chi2.size()) return tcs[from + best];
  const double y0 = chi2[best - 1], y1 = chi2[best], y2 = chi2[best + 1], curvature = y0 - 2.0 * y1 + y2;
  const double shift = curvature > 0.0 ? 0.5 * (y0 - y2) / curvature : 0.0;
  return tcs[from + best] * std::pow(tcs[from + best + 1] / tcs[from + best], std::clamp(shift, -0.5, 0.5));
}

// Eq. 6.20a: the delete-a-group jackknife of ln T_c. Each replicate fits the points' sigma^2
// without one stretch of the Allan sums' terms (AllanPoint::avar_without_group), weighted as the
// estimate is, on the grid within `window` steps of the estimate's; the variance is
// (G - 1)/G times the sum of squares of the replicates' ln T_c about their mean. The fitted
// points without replicates (the longest tau) are left out of every replicate. NaN when fewer
// than 5 points have replicates or a replicate fits none, `why` then saying which.
double jackknife_log_variance(const AllanResult& r, const std::vector<double>& tcs, std::size_t best, std::string& why) {
  constexpr std::size_t window = 40;  // +-0.47 decade on the 601-point scan of 7 decades and more
  const std::size_t groups = allan_jackknife_groups;
  const std::size_t from = best > window ? best - window : 0, to = std::min(tcs.size() - 1, best + window);
  std::vector<double> logs;
  for (std::size_t g = 0; g < groups; ++g) {
    std::vector<Point> pts;
    for (const AllanPoint& p : r.points)
      if (p.fitted && p.adev > 0.0 && p.edf > 0.0 && p.avar_without_group.size() == groups) {
        const double avar = p.avar_without_group[g];
        if (!(avar > 0.0)) {
          why = fmt::format("the Allan variance at tau = {:.4g} s without stretch {} of the record is 0", p.tau_s, g + 1);
          return std::nan("");
        }
        pts.push_back({p.tau_s, avar, p.edf / (2.0 * avar * avar)});
      }
    if (pts.size() < 5) {
      why = fmt::format("{} of the fitted points have jackknife replicates (the longest tau have none); it needs 5",
                        pts.size());
      return std::nan("");
    }
    const double tc = least_chi2_tc(pts, tcs, from, to);
    if (!std::isfinite(tc)) {
      why = fmt::format("without stretch {} of the record no Gauss-Markov term of positive variance fits", g + 1);
      return std::nan("");
    }
    logs.push_back(std::log(tc));
  }
  double mean = 0.0, ss = 0.0;
  for (double v : logs) mean += v / static_cast<double>(groups);
  for (double v : logs) ss += (v - mean) * (v - mean);
  return static_cast<double>(groups - 1) / static_cast<double>(groups) * ss;
}

}  // namespace

BiasCorrelation fit_bias_correlation(const AllanResult& r) {
  BiasCorrelation out;
  std::vector<Point> pts;
  for (const AllanPoint& p : r.points)
    if (p.fitted && p.adev > 0.0 && p.edf > 0.0) {
      const double avar = p.adev * p.adev;
      // var(sigma^2 estimate) = 2 sigma^4 / edf (chi-squared, Eq. 6.3).
      pts.push_back({p.tau_s, avar, p.edf / (2.0 * avar * avar)});
    }
  out.points = pts.size();
  if (pts.size() < 5) {
    out.reason = fmt::format("{} fitted points; the Gauss-Markov fit needs at least 5", pts.size());
    return out;
  }
  const double lo = pts.front().tau / 10.0, hi = pts.back().tau * 10.0;
  constexpr int grid = 600;
  std::vector<double> tcs(grid + 1), chi2(grid + 1);
  std::vector<Fit> fits(grid + 1);
  std::size_t best = 0;
  for (int i = 0; i <= grid; ++i) {
    const auto k = static_cast<std::size_t>(i);
    tcs[k] = lo * std::pow(hi / lo, static_cast<double>(i) / grid);
    fits[k] = best_fit(pts, tcs[k], true);
    chi2[k] = fits[k].chi2;
    if (chi2[k] < chi2[best]) best = k;
  }
  const double without = best_fit(pts, 1.0, false).chi2;
  if (!std::isfinite(chi2[best])) {
    out.reason = "no Gauss-Markov term of positive variance fits the curve";
    return out;
  }
  out.significance = std::isfinite(without) ? std::sqrt(std::max(0.0, without - chi2[best])) : 0.0;
  if (out.significance < r.significance) {
    out.reason = fmt::format(
        "a Gauss-Markov bias removes {:.3g} standard errors of the fit, below the {:g} that identify a term (Eq. 6.13)",
        out.significance, r.significance);
    return out;
  }
  if (best == 0 || best == static_cast<std::size_t>(grid)) {
    out.reason = fmt::format("the best correlation time lies at the edge of the scan, {:.4g} s to {:.4g} s: the record does not bound it", lo, hi);
    return out;
  }
  const double delta = chi2_quantile(r.ci_level, 1.0);
  std::size_t a = best, b = best;
  while (a > 0 && chi2[a - 1] <= chi2[best] + delta) --a;
  while (b < static_cast<std::size_t>(grid) && chi2[b + 1] <= chi2[best] + delta) ++b;
  if (a == 0 || b == static_cast<std::size_t>(grid)) {
    out.reason = fmt::format("the interval of the correlation time reaches the edge of the scan, {:.4g} s to {:.4g} s: the record does not bound it", lo, hi);
    return out;
  }
  // The minimum between grid points: a parabola in log T_c through the best point and its two neighbours.
  const double y0 = chi2[best - 1], y1 = chi2[best], y2 = chi2[best + 1];
  const double curvature = y0 - 2.0 * y1 + y2;
  const double step = std::log(hi / lo) / grid;
  const double shift = curvature > 0.0 ? 0.5 * (y0 - y2) / curvature : 0.0;
  const double tc = tcs[best] * std::exp(std::clamp(shift, -0.5, 0.5) * step);
  const Fit f = best_fit(pts, tc, true);
  const Fit& use = std::isfinite(f.chi2) ? f : fits[best];
  out.correlation_time_s = std::isfinite(f.chi2) ? tc : tcs[best];
  // The grid's interval, widened to hold the refined minimum.
  out.low_s = std::min(tcs[a], *out.correlation_time_s);
  out.high_s = std::max(tcs[b], *out.correlation_time_s);
  // Eq. 6.20a: the chi-squared profile takes the overlapping tau points as independent, so it is
  // too narrow (20 % coverage); the interval is at least the jackknife's, ln T_c -+ t sigma_J.
  std::string why_not;
  const double v = jackknife_log_variance(r, tcs, best, why_not);
  // One method (tc_interval_method): without a finite jackknife there is no interval, and no T_c.
  if (!std::isfinite(v)) {
    out.correlation_time_s.reset(), out.low_s.reset(), out.high_s.reset();
    out.reason = "the interval of the correlation time has no finite jackknife (Eq. 6.20a): " + why_not +
                 "; the chi-squared profile alone is too narrow to stand for it. Give tau below N/8 samples "
                 "(the default grid, 8 per decade, has them)";
    return out;
  }
  {
    const double groups = static_cast<double>(allan_jackknife_groups);
    const double t = boost::math::quantile(
        boost::math::students_t_distribution<double, detail::extended_policy>(groups - 1.0), 0.5 + 0.5 * r.ci_level);
    const double half = t * std::sqrt(v);
    out.low_s = std::min(*out.low_s, *out.correlation_time_s * std::exp(-half));
    out.high_s = std::max(*out.high_s, *out.correlation_time_s * std::exp(half));
  }
  if (*out.low_s < lo || *out.high_s > hi) {
    out.correlation_time_s.reset(), out.low_s.reset(), out.high_s.reset();
    out.reason = fmt::format("the interval of the correlation time reaches the edge of the scan, {:.4g} s to {:.4g} s: the record does not bound it", lo, hi);
    return out;
  }
  out.sigma = std::sqrt(use.c[1]);
  out.driving_density = *out.sigma * std::sqrt(2.0 / *out.correlation_time_s);
  return out;
}

}  // namespace gyrochain
