// The sensor noise model: normal deviates and the random rate terms of docs/theory.md 4.5 to 4.10.
#include "gyrochain/noise.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "gyrochain/error.hpp"
#include "gyrochain/units.hpp"

namespace gyrochain {

namespace {

// sin(2 pi u) and cos(2 pi u) for u in [0, 1), in plain IEEE double arithmetic: no libm, so the
// same bits with every C library (and no FMA: -ffp-contract=off). The reduction is exact: t = 4u,
// n = nearest integer of t (the 1.5 * 2^52 trick), r = t - n in [-1/2, 1/2]; then x = r pi/2 in
// [-pi/4, pi/4] and the FreeBSD/fdlibm k_sin and k_cos polynomials (Eq. 4.5). Measured error
// against a long-double reference: at most 1.8 ulp over 4e6 random u; sin(2 pi u) from libm of
// the rounded product 2 pi u is off by up to thousands of ulp near the zeros, because the product
// is rounded.
void sincos_2pi(double u, double& s, double& c) {
  constexpr double s1 = -1.66666666666666324348e-01, s2 = 8.33333333332248946124e-03,
                   s3 = -1.98412698298579493134e-04, s4 = 2.75573137070700676789e-06,
                   s5 = -2.50507602534068634195e-08, s6 = 1.58969099521155010221e-10;
  constexpr double c1 = 4.16666666666666019037e-02, c2 = -1.38888888888741095749e-03,
                   c3 = 2.48015872894767294178e-05, c4 = -2.75573143513906633035e-07,
                   c5 = 2.08757232129817482790e-09, c6 = -1.13596475577881948265e-11;
  constexpr double round_magic = 0x1.8p52, half_pi = std::numbers::pi / 2.0;
  const double t = 4.0 * u;
  const double n = (t + round_magic) - round_magic;
  const double x = (t - n) * half_pi;
  const double z = x * x, w = z * z;
  const double sr = s2 + z * (s3 + z * s4) + z * w * (s5 + z * s6);
  const double sk = x + z * x * (s1 + z * sr);
  const double cr = z * (c1 + z * (c2 + z * c3)) + w * w * (c4 + z * (c5 + z * c6));
  const double hz = 0.5 * z, om = 1.0 - hz;
  const double ck = om + (((1.0 - om) - hz) + z * cr);
  // Quadrant n mod 4 (n = 4 is quadrant 0): (s, c) = (sk, ck), (ck, -sk), (-sk, -ck), (-ck, sk).
  const bool odd = n == 1.0 || n == 3.0;
  const bool neg_s = n == 2.0 || n == 3.0;
  const bool neg_c = n == 1.0 || n == 2.0;
  const double a = odd ? ck : sk, b = odd ? sk : ck;
  s = neg_s ? -a : a;
  c = neg_c ? -b : b;
}

void check_rate(double fs, const char* parameter) {
  if (!(fs > 0.0) || !std::isfinite(fs)) throw InputError(parameter, "must be > 0 Hz, got " + format_shortest(fs));
}

void check_non_negative(double v, const char* parameter, const char* unit) {
  if (!(v >= 0.0) || !std::isfinite(v))
    throw InputError(parameter, std::string("must be >= 0 ") + unit + ", got " + format_shortest(v));
}

}  // namespace

void box_muller(const double* u1, const double* u2, std::size_t pairs, double* z) {
  for (std::size_t j = 0; j < pairs; ++j) {
    const double rad = std::sqrt(-2.0 * std::log(u1[j]));
    double s, c;
    sincos_2pi(u2[j], s, c);
    z[2 * j] = rad * c;
    z[2 * j + 1] = rad * s;
  }
}

NormalStream::NormalStream(std::uint64_t seed, std::uint64_t stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(stream)};
  gen_.seed(seq);
}

double NormalStream::operator()() {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  double u1;
  do u1 = uniform(); while (u1 == 0.0);  // ln 0 is not finite
  const double u2 = uniform();
  double z[2];
  box_muller(&u1, &u2, 1, z);
  spare_ = z[1];
  have_spare_ = true;
  return z[0];
}

double white_noise_sigma_dps(double n, double fs) { return n * std::sqrt(fs / 2.0); }

WhiteRateNoise::WhiteRateNoise(double n, double fs, NormalStream normal) : normal_(std::move(normal)) {
  check_non_negative(n, "density_dps_per_rthz", "deg/s/sqrt(Hz)");
  check_rate(fs, "sample_rate_hz");
  sigma_ = white_noise_sigma_dps(n, fs);
}


double white_noise_adev(double n, double tau_s) { return n / std::sqrt(2.0 * tau_s); }

double angle_random_walk_from_density(double n) { return n / std::sqrt(2.0); }

double density_from_angle_random_walk(double arw) { return std::sqrt(2.0) * arw; }

double per_rt_s_to_per_rt_h(double per_rt_s) { return per_rt_s * 60.0; }

GaussMarkovSum::GaussMarkovSum(const std::vector<GaussMarkovTerm>& terms, double h_s, NormalStream normal)
    : normal_(std::move(normal)) {
  if (!(h_s > 0.0) || !std::isfinite(h_s)) throw InputError("h_s", "must be > 0 s, got " + format_shortest(h_s));
  for (const GaussMarkovTerm& t : terms) {
    check_non_negative(t.sigma_dps, "sigma_dps", "deg/s");
    if (!(t.tau_s > 0.0)) throw InputError("tau_s", "must be > 0 s, got " + format_shortest(t.tau_s));
    // Exact sampling of dx = -x/T dt + sigma sqrt(2/T) dW over h (Eq. 4.8), from the stationary
    // distribution.
    terms_.push_back({std::exp(-h_s / t.tau_s), t.sigma_dps * std::sqrt(-std::expm1(-2.0 * h_s / t.tau_s)),
                      t.sigma_dps * normal_()});
  }
}

double GaussMarkovSum::next() {
  double v = 0.0;
  for (Term& t : terms_) {
    v += t.x;
    t.x = t.a * t.x + t.q * normal_();
  }
  return v;
}

std::vector<GaussMarkovTerm> bias_flicker_terms(double b_dps, double tau_max_s, double fs) {
  check_non_negative(b_dps, "b_dps", "deg/s");
  if (!(tau_max_s > 0.0) || !std::isfinite(tau_max_s))
    throw InputError("tau_max_s", "must be > 0 s, got " + format_shortest(tau_max_s));
  check_rate(fs, "sample_rate_hz");
  std::vector<GaussMarkovTerm> terms;
  if (b_dps == 0.0) return terms;
  // One term per decade of correlation time, of equal variance q^2: their PSDs sum to
  // q^2 / (2 ln 10 f) (two-sided) between the end terms, which is IEEE 952's B^2 / (2 pi f) for
  // q^2 = B^2 ln 10 / pi (Eq. 4.8). The top term at 10 tau_max keeps the floor up to tau_max.
  const double sigma = b_dps * std::sqrt(std::log(10.0) / std::numbers::pi);
  const double top = 10.0 * tau_max_s;
  // Down to the first term at or below one sample, 1/fs.
  const int count = 1 + std::max(0, static_cast<int>(std::ceil(std::log10(top * fs) - 1e-9)));
  for (int i = 0; i < count; ++i) terms.push_back({sigma, top * std::pow(10.0, -i)});
  return terms;
}

double gauss_markov_adev(const std::vector<GaussMarkovTerm>& terms, double tau_s) {
  double avar = 0.0;
  for (const GaussMarkovTerm& t : terms) {
    const double x = tau_s / t.tau_s;
    // sigma^2 (2x - 3 + 4 e^-x - e^-2x) / x^2 with x = tau/T; the bracket is 2x + 4 expm1(-x) -
    // expm1(-2x), and below x = 0.01 its series x^3 (2/3 - x/2 + 7x^2/30 - x^3/12) avoids the
    // cancellation (truncation ~ x^4 relative).
    double bracket;
    if (x < 0.01)
      bracket = x * x * x * (2.0 / 3.0 - x / 2.0 + 7.0 * x * x / 30.0 - x * x * x / 12.0);
    else
      bracket = 2.0 * x + 4.0 * std::expm1(-x) - std::expm1(-2.0 * x);
    avar += t.sigma_dps * t.sigma_dps * bracket / (x * x);
  }
  return std::sqrt(avar);
}

std::vector<GaussMarkovTerm> table_jitter_terms(double rate_jitter_dps, double jitter_correlation_s) {
  return {{rate_jitter_dps, jitter_correlation_s}};
}

RateRandomWalk::RateRandomWalk(double k, double fs, NormalStream normal) : normal_(std::move(normal)) {
  check_non_negative(k, "rrw_dps_per_rt_s", "deg/s/sqrt(s)");
  check_rate(fs, "sample_rate_hz");
  step_ = k * std::sqrt(1.0 / fs);
}

double rate_random_walk_adev(double k, double tau_s) { return k * std::sqrt(tau_s / 3.0); }

}  // namespace gyrochain
