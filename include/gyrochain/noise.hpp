// The sensor noise model: normal deviates, white rate noise, the flicker bias floor, rate random
// walk and the rate table's jitter, each with its analytic Allan deviation (docs/theory.md 4, 6).
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace gyrochain {

/// Box-Muller normals (Eq. 4.5): for j < pairs, z[2j] = r cos(2 pi u2[j]) and
/// z[2j + 1] = r sin(2 pi u2[j]), r = sqrt(-2 ln u1[j]), with u1 in (0, 1] and u2 in [0, 1).
/// sin and cos come from gyrochain's own polynomial, not libm, so the bits are the same with every
/// C library. `z` holds 2 * pairs values.
void box_muller(const double* u1, const double* u2, std::size_t pairs, double* z);

/// Standard normal deviates: Box-Muller (box_muller) on 53-bit uniforms from std::mt19937_64.
/// The same seed and stream give the same numbers on every platform (std::normal_distribution's
/// algorithm is implementation-defined). Each random term of the simulation has its own stream.
class NormalStream {
 public:
  /// The generator seeded by std::seed_seq{low and high 32 bits of seed, low 32 bits of stream}.
  NormalStream(std::uint64_t seed, std::uint64_t stream);
  /// The next deviate: the cosine of a new Box-Muller pair, then its sine.
  double operator()();

 private:
  double uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }
  std::mt19937_64 gen_;
  double spare_ = 0.0;
  bool have_spare_ = false;
};

/// White rate noise of one-sided amplitude spectral density n (deg/s/sqrt(Hz)) sampled at fs: the
/// discrete white sequence of rms sigma = n sqrt(fs/2) (Eq. 4.5).
class WhiteRateNoise {
 public:
  /// Noise of density_dps_per_rthz (deg/s/sqrt(Hz), 0 = none) at sample_rate_hz (Hz), drawn from
  /// `normal`. @throws InputError for a negative density or a sample rate that is not > 0.
  WhiteRateNoise(double density_dps_per_rthz, double sample_rate_hz, NormalStream normal);
  /// rms of one sample (deg/s).
  double sigma_dps() const { return sigma_; }
  /// The next sample (deg/s).
  double next() { return sigma_ * normal_(); }

 private:
  NormalStream normal_;
  double sigma_;
};

/// rms of one sample of white noise of density n (deg/s/sqrt(Hz)) at fs (Hz): n sqrt(fs/2) (Eq. 4.5).
double white_noise_sigma_dps(double density_dps_per_rthz, double sample_rate_hz);

/// (The rms of white rate noise through a band, Eq. 1.10, is white_noise_rms_dps in closed_form.hpp.)

/// Allan deviation (deg/s) at tau_s (s) of white rate noise of one-sided density n
/// (deg/s/sqrt(Hz)): n / sqrt(2 tau) (Eqs. 4.5 and 6.9).
double white_noise_adev(double density_dps_per_rthz, double tau_s);

/// The IEEE angle random walk N (deg/s/sqrt(s)) of a one-sided density n (deg/s/sqrt(Hz)):
/// N = n / sqrt(2) (Eqs. 4.5 and 6.9).
double angle_random_walk_from_density(double density_dps_per_rthz);

/// The one-sided density n (deg/s/sqrt(Hz)) of an angle random walk N (deg/s/sqrt(s)):
/// n = sqrt(2) N (Eq. 6.9).
double density_from_angle_random_walk(double arw_dps_per_rt_s);

/// A coefficient per sqrt(s) in the same unit per sqrt(h): 60 x. For the angle random walk N in
/// deg/s/sqrt(s) this is the IEEE figure 60 N deg/sqrt(h) (Eq. 6.6); for the density n in
/// deg/s/sqrt(Hz) it is the vendors' "n*60" deg/sqrt(h), a different number for the same noise
/// (Eq. 6.9: n = sqrt(2) N).
double per_rt_s_to_per_rt_h(double per_rt_s);

/// One first-order Gauss-Markov term: rms (deg/s) and correlation time (s).
struct GaussMarkovTerm {
  double sigma_dps = 0.0;
  double tau_s = 0.0;
};

/// A sum of independent first-order Gauss-Markov processes, each sampled exactly every h and
/// started in its stationary distribution (Eq. 4.8): the flicker bias floor (bias_flicker_terms)
/// and, with one term, the rate table's jitter (Eq. 4.10).
class GaussMarkovSum {
 public:
  /// The terms sampled every h_s (s), drawn from `normal`: one deviate per term now (the start)
  /// and one per term per sample. @throws InputError for h_s not > 0, a negative sigma or a
  /// correlation time not > 0.
  GaussMarkovSum(const std::vector<GaussMarkovTerm>& terms, double h_s, NormalStream normal);
  /// True when there are no terms (the sum is 0).
  bool empty() const { return terms_.empty(); }
  /// The current sample of the sum (deg/s), then every term steps to the next sample.
  double next();

 private:
  struct Term {
    double a, q, x;  // x[k+1] = a x[k] + q w[k]
  };
  NormalStream normal_;
  std::vector<Term> terms_;
};

/// The flicker bias floor of Eq. 4.8: a 1/f rate noise of IEEE 952 coefficient B (Allan-deviation
/// floor 0.664 B), as Gauss-Markov terms with correlation times 10 tau_max, tau_max, tau_max/10,
/// ... down to the first at or below one sample (1/fs), each of rms B sqrt(ln 10 / pi). Empty when
/// B is 0. @throws InputError for b_dps < 0, tau_max_s or sample_rate_hz not > 0 (or not finite).
std::vector<GaussMarkovTerm> bias_flicker_terms(double b_dps, double tau_max_s, double sample_rate_hz);

/// Allan deviation (deg/s) at averaging time tau_s (s) of a sum of independent Gauss-Markov terms:
/// the continuous-time formula of Eq. 4.8 summed over the terms. For bias_flicker_terms this is
/// the flicker floor, within 3 % of 0.664 B from 10 samples to tau_max.
double gauss_markov_adev(const std::vector<GaussMarkovTerm>& terms, double tau_s);

/// The rate table's jitter (Eq. 4.10): one Gauss-Markov term of rms rate_jitter_dps (deg/s) and
/// correlation time jitter_correlation_s (s).
std::vector<GaussMarkovTerm> table_jitter_terms(double rate_jitter_dps, double jitter_correlation_s);

/// Rate random walk (Eq. 4.9): c[0] = 0, c[k+1] = c[k] + K sqrt(h) w[k].
class RateRandomWalk {
 public:
  /// Walk of coefficient rrw_dps_per_rt_s (deg/s/sqrt(s), 0 = none) at sample_rate_hz (Hz), drawn
  /// from `normal`. @throws InputError for a negative K or a sample rate that is not > 0.
  RateRandomWalk(double rrw_dps_per_rt_s, double sample_rate_hz, NormalStream normal);
  /// The step rms K sqrt(h) (deg/s).
  double step_dps() const { return step_; }
  /// The current sample c[k] (deg/s), then the walk steps to c[k+1].
  double next() {
    const double c = c_;
    c_ += step_ * normal_();
    return c;
  }

 private:
  NormalStream normal_;
  double step_;
  double c_ = 0.0;
};

/// Allan deviation (deg/s) at tau_s (s) of a rate random walk of coefficient K (deg/s/sqrt(s)):
/// K sqrt(tau/3) (Eqs. 4.9 and 6.8).
double rate_random_walk_adev(double rrw_dps_per_rt_s, double tau_s);

}  // namespace gyrochain
