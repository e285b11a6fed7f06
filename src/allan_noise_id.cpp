// Power-law noise identification at one averaging factor: the lag-1 autocorrelation, or the B1
// ratio on short records (docs/theory.md Eq. 6.14, 6.15).
#include "gyrochain/allan_noise_id.hpp"

#include <cmath>
#include <vector>

#include "gyrochain/error.hpp"

namespace gyrochain {

double b1_expected(std::size_t n_averages, int mu) {
  if (n_averages < 2) throw InputError("n", "the B1 ratio needs at least 2 averages, got " + std::to_string(n_averages));
  const double n = static_cast<double>(n_averages);
  if (mu == 0) return n * std::log(n) / (2.0 * (n - 1.0) * std::log(2.0));
  return n * (1.0 - std::pow(n, mu)) / (2.0 * (n - 1.0) * (1.0 - std::pow(2.0, mu)));
}

namespace {

// Lag-1 autocorrelation of z about its mean; NaN when z is constant.
double lag1(const std::vector<double>& z) {
  double mean = 0.0;
  for (double v : z) mean += v;
  mean /= static_cast<double>(z.size());
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    const double a = z[i] - mean;
    den += a * a;
    if (i + 1 < z.size()) num += a * (z[i + 1] - mean);
  }
  return den > 0.0 ? num / den : std::nan("");
}

constexpr double pi = 3.14159265358979323846;

// The digamma function for x > 0 (recurrence up to 8, then the asymptotic series).
double digamma(double x) {
  double r = 0.0;
  while (x < 8.0) r -= 1.0 / x++;
  const double i2 = 1.0 / (x * x);
  return r + std::log(x) - 0.5 / x - i2 * (1.0 / 12 - i2 * (1.0 / 120 - i2 * (1.0 / 252 - i2 / 240)));
}

// Eq. 6.14a: the structure function E(x_{t+L} - x_t)^2 of discrete flicker angle, the Kasdin
// process of spectrum 1/(2 sin pi f): sum_{k=1..L} 1/(2k - 1) (up to a scale) = (psi(L + 1/2) -
// psi(1/2))/2.
double flicker_angle_structure(double lag) { return 0.5 * (digamma(lag + 0.5) - digamma(0.5)); }

// Eq. 6.14b: the lag-1 autocorrelation of a stationary d-times differenced angle, decimated by m, of
// the discrete power law S_x(f) = (2 sin pi f)^(alpha - 2):
// int S_x (2 sin pi f m)^(2d) cos(2 pi f m) df / int S_x (2 sin pi f m)^(2d) df over (0, 1/2).
// From m = 32 the continuous-time limit (flicker rate's (9 ln 3 - 8 ln 2)/(8 ln 2) - 1, random-walk
// rate's 1/4) is within 0.003 of it and is used.
double spectral_lag1(int alpha, std::size_t m, int d) {
  const double md = static_cast<double>(m);
  if (m >= 32 && d == 2 && alpha == -1) return (9.0 * std::log(3.0) - 8.0 * std::log(2.0)) / (8.0 * std::log(2.0)) - 1.0;
  if (m >= 32 && d == 2 && alpha == -2) return 0.25;
  constexpr int grid = 16384;
  double num = 0.0, den = 0.0;
  for (int i = 0; i < grid; ++i) {
    const double f = (i + 0.5) / (2.0 * grid);
    const double w = std::pow(2.0 * std::sin(pi * f), alpha - 2) * std::pow(2.0 * std::sin(pi * f * md), 2 * d);
    num += w * std::cos(2.0 * pi * f * md);
    den += w;
  }
  return num / den;
}

}  // namespace

double lag1_expected_delta(int alpha, std::size_t m, int d, std::size_t n) {
  if (m == 0) throw InputError("m", "the averaging factor must be >= 1");
  double r1 = std::nan("");
  if (d == 0 && alpha == 2) r1 = -1.0 / static_cast<double>(n);  // white angle about its mean
  else if (d == 1 && alpha == 2) r1 = -0.5;
  else if (d == 1 && alpha == 1) {
    const double md = static_cast<double>(m);
    r1 = flicker_angle_structure(2.0 * md) / (2.0 * flicker_angle_structure(md)) - 1.0;
  } else if (d == 1 && alpha == 0) r1 = 0.0;
  else if (d == 2 && alpha == 0) r1 = -0.5;
  else if (d == 2 && (alpha == -1 || alpha == -2)) r1 = spectral_lag1(alpha, m, d);
  else
    throw InputError("alpha", "no lag-1 expectation for alpha " + std::to_string(alpha) + " at d = " + std::to_string(d));
  return r1 / (1.0 + r1);
}

namespace {

// Eq. 6.14: the type whose expected delta at this d, m and n is nearest (boundaries at the
// midpoints). Riley and Greenhall's round(2 - 2 (delta + d)) takes the expectations of m = 1,
// delta = -alpha/2 - d + 1; averaging moves flicker angle's toward white angle's and flicker
// rate's toward random-walk rate's (at m = 64, d = 2: -0.277 and +0.200 where rounding puts the
// boundary at -0.25), so the rounding misnames both flicker types past m = 8. Beyond the last
// type (alpha < -2, a drift) the old rounding applies about random-walk rate's expectation.
int nearest_type(double delta, int d, std::size_t m, std::size_t n) {
  // d = 0 stops only for white angle: every other type's angle has delta near 1/2 or above
  // (flicker angle's is not stationary; it stays above 1/4 on average, 0.28 at m = 64 on 257
  // points, and goes on to d = 1, where it is told from white angle).
  static constexpr int at_d0[] = {2}, at_d1[] = {2, 1, 0}, at_d2[] = {0, -1, -2};
  const std::span<const int> types = d == 0 ? std::span<const int>(at_d0) : d == 1 ? std::span<const int>(at_d1)
                                                                                   : std::span<const int>(at_d2);
  // The types in order of increasing expected delta (decreasing alpha).
  int best = types.front();
  double prev = lag1_expected_delta(types.front(), m, d, n);
  for (std::size_t i = 1; i < types.size(); ++i) {
    const double next = lag1_expected_delta(types[i], m, d, n);
    if (delta > 0.5 * (prev + next)) best = types[i];
    prev = next;
  }
  if (d == 2 && best == -2 && delta > prev) best = -2 - static_cast<int>(std::lround(2.0 * (delta - prev)));
  return best;
}

}  // namespace

std::optional<NoiseIdentification> identify_noise(std::span<const double> cum, std::size_t m) {
  const std::size_t n = cum.size() - 1;
  if (m == 0 || 2 * m > n) throw InputError("m", "the averaging factor " + std::to_string(m) + " needs 1 <= m <= N/2 = " + std::to_string(n / 2));
  const std::size_t count = n / m;
  if (count < b1_min_averages) return std::nullopt;
  // The m-sample averages from the sums: O(N/m), not O(N).
  std::vector<double> z(count);
  const double md = static_cast<double>(m);
  for (std::size_t i = 0; i < count; ++i) z[i] = (cum[(i + 1) * m] - cum[i * m]) / md;
  NoiseIdentification id;
  id.averages = count;
  if (count >= lag1_min_averages) {
    // Riley and Greenhall's method on phase data (theta = 1): the angle, i.e. the sums, decimated
    // by m. Once differenced it is the averaged rate that Stable32 starts from on frequency data,
    // with the same delta; starting a step earlier keeps white angle at delta near 0, where
    // r1/(1 + r1) is steady, rather than at r1 near -1/2, where it is four times as noisy.
    // dmax = 2 reaches alpha = -2 (random-walk rate), the last the Allan variance converges for.
    std::vector<double> x(count + 1);
    for (std::size_t i = 0; i <= count; ++i) x[i] = cum[i * m];
    constexpr int d_max = 2;
    for (int d = 0;; ++d) {
      const double r1 = lag1(x);
      if (!std::isfinite(r1)) return std::nullopt;
      const double delta = r1 / (1.0 + r1);
      if (delta < 0.25 || d >= d_max) {
        id.estimate = 2.0 - 2.0 * (delta + d);
        id.alpha = nearest_type(delta, d, m, count + 1);
        id.method = "lag-1 autocorrelation";
        return id;
      }
      for (std::size_t i = 0; i + 1 < x.size(); ++i) x[i] = x[i + 1] - x[i];
      x.pop_back();
    }
  }
  // B1: the sample variance of the averages over their non-overlapping Allan variance.
  double mean = 0.0;
  for (double v : z) mean += v;
  mean /= static_cast<double>(count);
  double var = 0.0, avar = 0.0;
  for (std::size_t i = 0; i < count; ++i) var += (z[i] - mean) * (z[i] - mean);
  var /= static_cast<double>(count - 1);
  for (std::size_t i = 0; i + 1 < count; ++i) avar += (z[i + 1] - z[i]) * (z[i + 1] - z[i]);
  avar /= 2.0 * static_cast<double>(count - 1);
  if (!(avar > 0.0)) return std::nullopt;
  const double b1 = var / avar;
  // The mu whose expected B1 is nearest on a log scale: boundaries at the geometric means of
  // neighbours, mu = -2 (white or flicker angle) to 1 (random-walk rate), as Stable32.
  int mu = -2;
  while (mu < 1 && b1 > std::sqrt(b1_expected(count, mu) * b1_expected(count, mu + 1))) ++mu;
  id.estimate = b1;
  id.alpha = mu == -2 ? 2 : -mu - 1;
  id.method = "B1 ratio";
  return id;
}

}  // namespace gyrochain
