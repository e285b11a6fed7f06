// Equivalent degrees of freedom of the overlapping Allan variance for each power-law noise type:
// the approximations of NIST SP 1065 Table 5 and Greenhall's algorithm (Greenhall and Riley 2003).
#pragma once

#include <cstddef>
#include <optional>
#include <string>

namespace gyrochain {

/// The power-law noise types by alpha, S_y(f) ~ f^alpha for the rate y (SP 1065 §5.2), in the
/// gyro's terms: +2 white angle (IEEE 952 quantization Q), +1 flicker angle (no IEEE 952 term),
/// 0 white rate (N), -1 flicker rate (B), -2 random-walk rate (K), -3 flicker-walk rate (the
/// tau^1 slope of the ramp R), -4 random-run rate (no term).
/// Returns the name, e.g. "white rate"; "alpha = 5" outside +2 to -4.
std::string noise_type_name(int alpha);

/// The IEEE 952 terms of Eq. 6.5, each with its power-law noise: quantization Q (white angle),
/// angle random walk N (white rate), bias instability B (flicker rate), rate random walk K
/// (random-walk rate) and rate ramp R (the flicker-walk rate's tau^1 slope).
enum class NoiseTerm { quantization, angle_random_walk, bias_instability, rate_random_walk, rate_ramp };

/// The term's letter: "Q", "N", "B", "K" or "R" (allan's text, --json's noise_term, the report).
const char* to_string(NoiseTerm term);

/// The alpha of the term's noise (noise_type_name): +2, 0, -1, -2, -3.
int noise_term_alpha(NoiseTerm term);

/// The term with its noise's name, e.g. "N, white rate" (--json's model_noise, the report, the notes).
std::string noise_term_name(NoiseTerm term);

/// The IEEE 952 term of noise_type_name's alpha; none for flicker angle, random-run rate and any
/// other alpha.
std::optional<NoiseTerm> noise_type_term(int alpha);

/// Eq. 6.3: the edf of the overlapping Allan variance at averaging factor m on nx phase points
/// (nx = samples + 1) by the approximations of NIST SP 1065 Table 5 (Howe, Allan and Barnes
/// 1981), for alpha +2 (white PM), +1 (flicker PM), 0 (white FM), -1 (flicker FM), -2 (RW FM);
/// at least 1. Not used for the intervals (Eq. 6.3a is); kept for comparison with tools that do.
/// @throws InputError ("alpha: ...") for alpha outside +2 to -2, ("m: ...") unless 1 <= m and
///         2m < nx.
double edf_sp1065(int alpha, std::size_t nx, std::size_t m);

/// Eq. 6.3a: the edf of the overlapping Allan variance at averaging factor m on nx phase points
/// by Greenhall's algorithm (C. A. Greenhall and W. J. Riley, "Uncertainty of stability variances
/// based on finite differences", Proc. 35th PTTI, 2003: Eq. 7-10, Tables 2 and 3, the alpha = 2
/// sum of §4), for alpha +2 to -2 (the second difference converges for alpha > -3).
/// @throws InputError ("alpha: ...") for alpha outside +2 to -2, ("m: ...") unless 1 <= m and
///         2m < nx.
double edf_greenhall(int alpha, std::size_t nx, std::size_t m, bool point_phase = false);

/// The variance shares of a sum of independent power-law noises at one tau: sigma^2 = sum of the
/// shares (any unit); alpha +2 (white angle, iid angle samples), 0, -1, -2 (rate noises).
struct NoiseShares {
  double white_angle = 0.0;       ///< alpha = +2
  double white_rate = 0.0;        ///< alpha = 0
  double flicker_rate = 0.0;      ///< alpha = -1
  double random_walk_rate = 0.0;  ///< alpha = -2
};

/// Eq. 6.3b: the edf of the overlapping Allan variance at m on nx phase points for a sum of
/// independent noises: Greenhall's BasicSum over the sum of their covariances (each the s_z of
/// its alpha with the angle point-sampled, white angle's the exact lags 0, m, 2m), all J lags
/// (summed exactly up to 3000, by Simpson's rule on each unit of t beyond). With one share it is
/// edf_greenhall(alpha, nx, m, true) (for J <= 100 exactly, else within its Table 2 rounding).
/// @throws InputError ("m: ...") as edf_greenhall, ("shares: ...") unless all are >= 0 and one > 0.
double edf_greenhall_mix(const NoiseShares& shares, std::size_t nx, std::size_t m);

namespace detail {
/// Greenhall's s_z(t) of Eq. 9 for the second difference (d = 2) with filter factor F (F = 0
/// standing for F = infinity), exposed for the tests of Table 3 (b0 + b1 ln m for alpha = 1).
double greenhall_sz(double t, double f, int alpha);
/// Greenhall's BasicSum of Eq. 10 (d = 2): J terms of M, stride S, filter factor F (0: infinity).
double greenhall_basic_sum(double j, double m_count, double s, double f, int alpha);
}  // namespace detail

}  // namespace gyrochain
