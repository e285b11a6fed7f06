// The all-pole prototypes: poles computed, cross-checked against their closed forms and the
// reverse Bessel polynomial (docs/theory.md Eq. 9.18-9.21).
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <numbers>

#include "gyrochain/error.hpp"
#include "gyrochain/filter_design.hpp"

using namespace gyrochain;

TEST_CASE("Butterworth sections: Q from the closed form, all at the cutoff, -3 dB at 1 rad/s", "[filter_design]") {
  for (int n = 1; n <= max_filter_order; ++n) {
    const auto s = filter_sections(FilterResponse::butterworth, n);
    REQUIRE(static_cast<int>(s.size()) == (n + 1) / 2);
    int order = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      order += s[i].order;
      CHECK(s[i].w0 == Approx(1.0).epsilon(1e-12));
    }
    CHECK(order == n);
    // Q_k = 1 / (2 sin((2k - 1) pi / 2n)) for the pairs, k = 1..floor(n/2), by rising Q.
    std::size_t first_pair = n % 2;
    for (int k = n / 2; k >= 1; --k) {
      const double q = 1.0 / (2.0 * std::sin((2.0 * k - 1.0) * std::numbers::pi / (2.0 * n)));
      CHECK(s[first_pair + (n / 2 - k)].q == Approx(q).epsilon(1e-12));
    }
    CHECK(filter_magnitude(FilterResponse::butterworth, n, 1.0) == Approx(std::sqrt(0.5)).epsilon(1e-12));
    // Maximally flat: |H|^2 = 1 / (1 + w^2n).
    CHECK(filter_magnitude(FilterResponse::butterworth, n, 3.0) == Approx(1.0 / std::sqrt(1.0 + std::pow(9.0, n))).epsilon(1e-10));
  }
  CHECK(filter_sections(FilterResponse::butterworth, 2)[0].q == Approx(std::sqrt(0.5)));
}

TEST_CASE("Bessel poles are the reverse Bessel polynomial's roots, scaled to -3 dB at 1 rad/s", "[filter_design]") {
  CHECK(reverse_bessel_coefficients(3) == std::vector<double>{15.0, 15.0, 6.0, 1.0});
  CHECK(reverse_bessel_coefficients(4) == std::vector<double>{105.0, 105.0, 45.0, 10.0, 1.0});
  for (int n = 1; n <= max_filter_order; ++n) {
    const auto a = reverse_bessel_coefficients(n);
    const auto poles = filter_poles(FilterResponse::bessel, n);
    int order = 0;
    for (const auto& p : poles) order += p.imag() == 0.0 ? 1 : 2;
    REQUIRE(order == n);
    // Undo the -3 dB scaling with w3 from the magnitude itself: every pole times w3 is a root.
    double lo = 0.1, hi = 10.0;
    auto mag = [&](double w) {
      std::complex<double> v = 0.0;
      const std::complex<double> s(0.0, w);
      for (std::size_t k = a.size(); k-- > 0;) v = v * s + a[k];
      return a[0] / std::abs(v);
    };
    for (int i = 0; i < 200; ++i) (mag(0.5 * (lo + hi)) > std::sqrt(0.5) ? lo : hi) = 0.5 * (lo + hi);
    const double w3 = 0.5 * (lo + hi);
    for (const auto& p : poles) {
      std::complex<double> v = 0.0;
      for (std::size_t k = a.size(); k-- > 0;) v = v * (p * w3) + a[k];
      CHECK(std::abs(v) < 1e-9 * a[0]);
      CHECK(p.real() < 0.0);
    }
    CHECK(filter_magnitude(FilterResponse::bessel, n, 1.0) == Approx(std::sqrt(0.5)).epsilon(1e-9));
    CHECK(filter_magnitude(FilterResponse::bessel, n, 0.37) == Approx(mag(0.37 * w3)).epsilon(1e-9));
  }
}

TEST_CASE("Bessel sections of orders 2 and 3 agree with their closed forms", "[filter_design]") {
  // n = 2: theta = s^2 + 3 s + 3, so w0 = sqrt 3 and Q = 1/sqrt 3 before scaling; |H|^2 = 1/2 at
  // x = w^2 with x^2 + 3 x - 9 = 0.
  const double w3_2 = std::sqrt((-3.0 + std::sqrt(45.0)) / 2.0);
  const auto s2 = filter_sections(FilterResponse::bessel, 2);
  REQUIRE(s2.size() == 1);
  CHECK(s2[0].w0 == Approx(std::sqrt(3.0) / w3_2).epsilon(1e-12));  // 1.2720
  CHECK(s2[0].q == Approx(1.0 / std::sqrt(3.0)).epsilon(1e-12));
  // n = 3: theta = s^3 + 6 s^2 + 15 s + 15; |H|^2 = 1/2 at x = w^2 with x^3 + 6 x^2 + 45 x - 225 = 0.
  double lo = 1.0, hi = 5.0;
  for (int i = 0; i < 200; ++i) {
    const double x = 0.5 * (lo + hi);
    (x * x * x + 6.0 * x * x + 45.0 * x - 225.0 < 0.0 ? lo : hi) = x;
  }
  const double w3_3 = std::sqrt(0.5 * (lo + hi));
  // The real root of theta_3, by bisection on [-3, -2].
  double a = -3.0, b = -2.0;
  auto th = [](double s) { return s * s * s + 6.0 * s * s + 15.0 * s + 15.0; };
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    (th(m) < 0.0 ? a : b) = m;
  }
  const double real = -0.5 * (a + b);
  // The pair: theta_3 / (s + real) = s^2 + (6 - real) s + 15 / real.
  const double w0 = std::sqrt(15.0 / real), q = w0 / (6.0 - real);
  const auto s3 = filter_sections(FilterResponse::bessel, 3);
  REQUIRE(s3.size() == 2);
  CHECK(s3[0].order == 1);
  CHECK(s3[0].w0 == Approx(real / w3_3).epsilon(1e-9));  // 1.3227
  CHECK(s3[1].w0 == Approx(w0 / w3_3).epsilon(1e-9));    // 1.4476
  CHECK(s3[1].q == Approx(q).epsilon(1e-9));             // 0.6910
}

TEST_CASE("Bessel's group delay is flat where Butterworth's is not", "[filter_design]") {
  for (int n = 3; n <= max_filter_order; ++n) {
    const double bessel = filter_group_delay(FilterResponse::bessel, n, 0.8) / filter_group_delay(FilterResponse::bessel, n, 0.0);
    const double butter = filter_group_delay(FilterResponse::butterworth, n, 0.8) / filter_group_delay(FilterResponse::butterworth, n, 0.0);
    CHECK(std::abs(bessel - 1.0) < 0.12);
    CHECK(butter > 1.3);
  }
  // Butterworth attenuates more at the same order: why a plain rejection requirement picks it.
  CHECK(filter_magnitude(FilterResponse::butterworth, 4, 3.0) < filter_magnitude(FilterResponse::bessel, 4, 3.0));
}

TEST_CASE("the alias rejection to the LSB and the order limits", "[filter_design]") {
  CHECK(lsb_rejection_db(12) == Approx(74.0));
  CHECK(lsb_rejection_db(16) == Approx(98.08));
  CHECK_THROWS_AS(filter_sections(FilterResponse::bessel, 0), InputError);
  CHECK_THROWS_AS(filter_sections(FilterResponse::butterworth, max_filter_order + 1), InputError);
}
