// All-pole low-pass prototypes (Butterworth, Bessel) up to 8th order, split into the first- and
// second-order sections a cascade builds, and the alias rejection that reaches an ADC's LSB
// (docs/theory.md Eq. 9.18-9.21).
#pragma once

#include <complex>
#include <string>
#include <vector>

namespace gyrochain {

/// The all-pole responses the synthesis offers.
enum class FilterResponse { butterworth, bessel };

/// "Butterworth" or "Bessel".
std::string to_string(FilterResponse r);

/// The highest order the cascade builds.
inline constexpr int max_filter_order = 8;

/// One section of the cascade, normalised to the whole filter's -3 dB frequency (1 rad/s).
struct FilterSection {
  int order = 2;        ///< 1 (a real pole) or 2 (a conjugate pair)
  double w0 = 1.0;      ///< the section's natural frequency / the filter's -3 dB frequency
  double q = 0.5;       ///< the section's Q (0.5 for a first-order section, unused)
};

/// The poles of the prototype with its -3 dB frequency at 1 rad/s, left half plane, upper-half
/// conjugates and real poles only once each, in no particular order (Eq. 9.18, 9.19).
/// Butterworth: s_k = exp(j pi (2k + n - 1) / 2n). Bessel: the roots of the reverse Bessel
/// polynomial theta_n (Aberth iteration), scaled from unit group delay to -3 dB at 1 rad/s.
/// @throws InputError naming "order" outside 1..max_filter_order.
std::vector<std::complex<double>> filter_poles(FilterResponse r, int order);

/// The sections of the prototype (Eq. 9.20: w0 = |p|, Q = |p| / (-2 Re p)), the real pole first,
/// then the pairs by rising Q (the low-Q sections first keep the peaking sections' swing small).
std::vector<FilterSection> filter_sections(FilterResponse r, int order);

/// |H(j w)| of the prototype at w (rad/s, normalised), from its sections.
double filter_magnitude(FilterResponse r, int order, double w);

/// Group delay (s, normalised) of the prototype at w, from its sections.
double filter_group_delay(FilterResponse r, int order, double w);

/// The coefficients a_0..a_n of the reverse Bessel polynomial theta_n(s) = sum a_k s^k,
/// a_k = (2n - k)! / (2^(n-k) k! (n-k)!) (Eq. 9.19).
std::vector<double> reverse_bessel_coefficients(int order);

/// Eq. 9.21: the alias rejection that brings a full-scale tone at fs/2 below one LSB of an
/// N-bit ADC, 6.02 N + 1.76 dB (the ideal SNR of a full-scale sine).
double lsb_rejection_db(int bits);

}  // namespace gyrochain
