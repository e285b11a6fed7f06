// Equivalent degrees of freedom of the overlapping Allan variance: SP 1065 Table 5 and Greenhall's
// algorithm (docs/theory.md Eq. 6.3, 6.3a).
#include "gyrochain/allan_edf.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "gyrochain/error.hpp"
#include "allan_passes.hpp"
#include "extended_real.hpp"

namespace gyrochain {

std::string noise_type_name(int alpha) {
  switch (alpha) {
    case 2: return "white angle";
    case 1: return "flicker angle";
    case 0: return "white rate";
    case -1: return "flicker rate";
    case -2: return "random-walk rate";
    case -3: return "flicker-walk rate";
    case -4: return "random-run rate";
    default: return "alpha = " + std::to_string(alpha);
  }
}

const char* to_string(NoiseTerm term) {
  switch (term) {
    case NoiseTerm::quantization: return "Q";
    case NoiseTerm::angle_random_walk: return "N";
    case NoiseTerm::bias_instability: return "B";
    case NoiseTerm::rate_random_walk: return "K";
    case NoiseTerm::rate_ramp: break;
  }
  return "R";
}

int noise_term_alpha(NoiseTerm term) {
  switch (term) {
    case NoiseTerm::quantization: return 2;
    case NoiseTerm::angle_random_walk: return 0;
    case NoiseTerm::bias_instability: return -1;
    case NoiseTerm::rate_random_walk: return -2;
    case NoiseTerm::rate_ramp: break;
  }
  return -3;
}

std::string noise_term_name(NoiseTerm term) {
  return std::string(to_string(term)) + ", " + noise_type_name(noise_term_alpha(term));
}

std::optional<NoiseTerm> noise_type_term(int alpha) {
  switch (alpha) {
    case 2: return NoiseTerm::quantization;
    case 0: return NoiseTerm::angle_random_walk;
    case -1: return NoiseTerm::bias_instability;
    case -2: return NoiseTerm::rate_random_walk;
    case -3: return NoiseTerm::rate_ramp;
    default: return std::nullopt;
  }
}

namespace {

void check_edf_args(int alpha, std::size_t nx, std::size_t m) {
  if (alpha < -2 || alpha > 2)
    throw InputError("alpha", std::to_string(alpha) + " is outside +2 to -2 (the Allan variance's power-law noises)");
  if (m < 1 || 2 * m >= nx)
    throw InputError("m", "the averaging factor " + std::to_string(m) + " needs 1 <= m and 2m < " + std::to_string(nx) +
                              " phase points");
}

}  // namespace

double edf_sp1065(int alpha, std::size_t nx_points, std::size_t m_factor) {
  check_edf_args(alpha, nx_points, m_factor);
  const double n = static_cast<double>(nx_points), m = static_cast<double>(m_factor);
  double e = 0.0;
  switch (alpha) {
    case 2: e = (n + 1.0) * (n - 2.0 * m) / (2.0 * (n - m)); break;
    case 1: e = std::exp(std::sqrt(std::log((n - 1.0) / (2.0 * m)) * std::log((2.0 * m + 1.0) * (n - 1.0) / 4.0))); break;
    case 0: e = (3.0 * (n - 1.0) / (2.0 * m) - 2.0 * (n - 2.0) / n) * 4.0 * m * m / (4.0 * m * m + 5.0); break;
    case -1:
      e = m_factor == 1 ? 2.0 * (n - 2.0) * (n - 2.0) / (2.3 * n - 4.9) : 5.0 * n * n / (4.0 * m * (n + 3.0 * m));
      break;
    default: e = (n - 2.0) / m * ((n - 1.0) * (n - 1.0) - 3.0 * m * (n - 1.0) + 4.0 * m * m) / ((n - 3.0) * (n - 3.0));
  }
  // Flicker PM's logarithms turn negative when 2m > n - 1; every formula is meant for edf >= 1.
  return std::isfinite(e) ? std::max(1.0, e) : 1.0;
}

namespace detail {

namespace {

// Greenhall and Riley's s_w(t) for the power-law exponent alpha (the generalized autocovariance of
// the phase's integral, up to a constant): -|t|, t^2 ln|t|, |t|^3, -t^4 ln|t|, |t|^5 for alpha
// +2 to -2, and their continuation in alpha + 2 for F = infinity. In long double (natively;
// extended_real.hpp): s_x is a second difference at step 1/F, which cancels all but about
// 2 log10(F) digits.
detail::extended sw(detail::extended t, int alpha) {
  using ld = detail::extended;
  const ld a = std::fabs(t);
  switch (alpha) {
    case 2: return -a;
    case 1: return a == ld(0.0) ? ld(0.0) : t * t * std::log(a);
    case 0: return a * a * a;
    case -1: return a == ld(0.0) ? ld(0.0) : -t * t * t * t * std::log(a);
    default: return a * a * a * a * a;  // -2
  }
}

// s_x(t): the first difference of the phase's integral over tau with F sub-averages (the
// unmodified variance has F = m); F = 0 stands for infinity, whose limit is s_w at alpha + 2.
detail::extended sx(detail::extended t, detail::extended f, int alpha) {
  using ld = detail::extended;
  if (f == ld(0.0)) return sw(t, alpha + 2);
  return f * f * (ld(2.0) * sw(t, alpha) - sw(t - ld(1.0) / f, alpha) - sw(t + ld(1.0) / f, alpha));
}

}  // namespace

double greenhall_sz(double t, double f, int alpha) {
  // The second difference (d = 2) of s_x at unit steps: binomial weights 6, -4, -4, 1, 1.
  using ld = detail::extended;
  const ld x = t, F = f;
  return static_cast<double>(ld(6.0) * sx(x, F, alpha) - ld(4.0) * sx(x - ld(1.0), F, alpha) - ld(4.0) * sx(x + ld(1.0), F, alpha) +
                             sx(x - ld(2.0), F, alpha) + sx(x + ld(2.0), F, alpha));
}

double greenhall_basic_sum(double j, double m_count, double s, double f, int alpha) {
  const double z0 = greenhall_sz(0.0, f, alpha);
  double sum = z0 * z0 + (1.0 - j / m_count) * std::pow(greenhall_sz(j / s, f, alpha), 2);
  for (double k = 1.0; k < j; k += 1.0) sum += 2.0 * (1.0 - k / m_count) * std::pow(greenhall_sz(k / s, f, alpha), 2);
  return sum;
}

}  // namespace detail

double edf_greenhall(int alpha, std::size_t nx_points, std::size_t m_factor, bool point_phase) {
  check_edf_args(alpha, nx_points, m_factor);
  using detail::greenhall_basic_sum;
  using detail::greenhall_sz;
  constexpr double d = 2.0;        // the Allan variance is a second difference of phase
  constexpr double j_max = 100.0;  // the paper's limit on the terms summed
  const double n = static_cast<double>(nx_points), m = static_cast<double>(m_factor);
  // Unmodified (F = m), overlapping (stride S = m): the filter spans L = m/F + m d phase steps and
  // M = 1 + floor(S (N - L)/m) = N - 2m differences enter the estimate.
  const double f = m, s = m;
  const double m_count = 1.0 + std::floor(s * (n - (m / f + m * d)) / m);
  const double j = std::min(m_count, (d + 1.0) * s);
  const double r = m_count / s;
  double inv = 0.0;
  if (alpha == 2) {
    // White PM: the differences are sums of independent phase points, correlated only at lags l m
    // (l = 1, 2) with weights binom(4, 2 - l): exact, and the paper's a0 = 35/18, a1 = 1 once
    // r > 2.
    const double c[3] = {6.0, 4.0, 1.0};
    double sum = c[0] * c[0];
    for (int l = 1; l <= 2; ++l)
      if (l < r) sum += 2.0 * (1.0 - l / r) * c[l] * c[l];
    inv = sum / (m_count * c[0] * c[0]);
  } else if (alpha == 1) {
    // Flicker PM: s_z(0, m) grows as b0 + b1 ln m (Table 3: 15.23, 12 for d = 2).
    if (j <= j_max) {
      inv = greenhall_basic_sum(j, m_count, s, f, 1) / (std::pow(greenhall_sz(0.0, f, 1), 2) * m_count);
    } else {
      const double b = 15.23 + 12.0 * std::log(m);
      if (r > d + 1.0) {
        inv = (790.0 - 410.0 / r) / (b * b * r);  // Table 2, alpha = 1, d = 2
      } else {
        const double mp = j_max / r;
        inv = greenhall_basic_sum(j_max, j_max, mp, mp, 1) / (b * b * j_max);
      }
    }
  } else {
    if (j <= j_max) {
      // F = m exactly while the sum reaches no further than j_max; beyond, its limit F = infinity.
      const double fp = !point_phase && m * (d + 1.0) <= j_max ? m : 0.0;
      inv = greenhall_basic_sum(j, m_count, s, fp, alpha) / (std::pow(greenhall_sz(0.0, fp, alpha), 2) * m_count);
    } else if (r > d + 1.0) {
      // Table 2, d = 2: a0, a1 for alpha 0, -1, -2.
      const double a0 = alpha == 0 ? 2.0 / 3.0 : alpha == -1 ? 0.852 : 1.079;
      const double a1 = alpha == 0 ? 1.0 / 3.0 : alpha == -1 ? 0.375 : 0.368;
      inv = (a0 - a1 / r) / r;
    } else {
      const double mp = j_max / r;
      inv = greenhall_basic_sum(j_max, j_max, mp, 0.0, alpha) / (std::pow(greenhall_sz(0.0, 0.0, alpha), 2) * j_max);
    }
  }
  return 1.0 / inv;
}

double edf_greenhall_mix(const NoiseShares& v, std::size_t nx_points, std::size_t m_factor) {
  detail::MixtureLags kept;
  return detail::edf_greenhall_mix(v, nx_points, m_factor, kept);
}

double detail::edf_greenhall_mix(const NoiseShares& v, std::size_t nx_points, std::size_t m_factor, MixtureLags& kept) {
  check_edf_args(0, nx_points, m_factor);
  const double shares[3] = {v.white_rate, v.flicker_rate, v.random_walk_rate};
  const int alphas[3] = {0, -1, -2};
  double total = v.white_angle;
  for (double x : shares) total += x;
  if (!(v.white_angle >= 0.0 && shares[0] >= 0.0 && shares[1] >= 0.0 && shares[2] >= 0.0) || !(total > 0.0) ||
      !std::isfinite(total))
    throw InputError("shares", "the variance shares must be >= 0 and finite, one of them > 0");
  const double n = static_cast<double>(nx_points), s = static_cast<double>(m_factor);
  const double m_count = n - 2.0 * s;  // M of edf_greenhall (F = S = m)
  const double j_end = std::min(m_count, 3.0 * s);
  double z0[3];
  for (int k = 0; k < 3; ++k) z0[k] = detail::greenhall_sz(0.0, 0.0, alphas[k]);
  // s_z at the lags below depends on nx, m and alpha only, and an analysis asks for the mixture
  // at each m twice with other shares: `kept` holds the values (in the order the sums below ask
  // for them, which nx and m fix) and they are read back, the same bits.
  const std::vector<double>* column[3] = {nullptr, nullptr, nullptr};
  std::vector<double> fresh[3];
  for (int k = 0; k < 3; ++k)
    for (const MixtureLags::Column& e : kept.columns)
      if (shares[k] > 0.0 && e.nx == nx_points && e.m == m_factor && e.alpha == alphas[k]) column[k] = &e.sz;
  std::size_t asked = 0;
  // The rate noises' covariance at lag j, as a fraction of sigma^2 at lag 0 times their share.
  const auto rate_cov = [&](double j) {
    double c = 0.0;
    for (int k = 0; k < 3; ++k)
      if (shares[k] > 0.0) {
        double z = 0.0;
        if (column[k]) z = (*column[k])[asked];
        else fresh[k].push_back(z = detail::greenhall_sz(j / s, 0.0, alphas[k]));
        c += shares[k] * z / z0[k];
      }
    ++asked;
    return c;
  };
  // White angle: iid angle samples, second differences correlated only at lags m and 2m by
  // -4/6 and 1/6.
  const auto angle_cov = [&](double j) {
    return j == s ? -4.0 / 6.0 * v.white_angle : j == 2.0 * s ? v.white_angle / 6.0 : 0.0;
  };
  const auto g = [&](double j, double c) { return (1.0 - j / m_count) * c * c; };
  double sum = 0.0;
  if (j_end <= 3000.0) {
    for (double j = 1.0; j < j_end; j += 1.0) sum += 2.0 * g(j, rate_cov(j) + angle_cov(j));
  } else {
    // sum_{j=1}^{J-1} g(j) = integral_0^J g - (g(0) + g(J))/2 (Euler-Maclaurin; g is smooth
    // between the knots of s_z at t = 1, 2, where the pieces meet), then the white-angle lags.
    constexpr int steps = 400;  // per unit of t, even for Simpson
    double integral = 0.0;
    for (double t0 = 0.0; t0 * s < j_end; t0 += 1.0) {
      const double a = t0 * s, b = std::min(j_end, (t0 + 1.0) * s), h = (b - a) / steps;
      double part = g(a, rate_cov(a)) + g(b, rate_cov(b));
      for (int i = 1; i < steps; ++i) part += (i % 2 ? 4.0 : 2.0) * g(a + i * h, rate_cov(a + i * h));
      integral += part * h / 3.0;
    }
    sum = 2.0 * (integral - 0.5 * (g(0.0, rate_cov(0.0)) + g(j_end, rate_cov(j_end))));
    for (double j : {s, 2.0 * s})
      if (j < j_end) sum += 2.0 * (g(j, rate_cov(j) + angle_cov(j)) - g(j, rate_cov(j)));
  }
  sum += total * total + g(j_end, rate_cov(j_end) + angle_cov(j_end));
  for (int k = 0; k < 3; ++k)
    if (!fresh[k].empty()) kept.columns.push_back({nx_points, m_factor, alphas[k], std::move(fresh[k])});
  return m_count * total * total / sum;
}

}  // namespace gyrochain
