// Tests of the Allan variance's degrees of freedom: SP 1065 Table 5 written out again here, and
// Greenhall's algorithm against the constants tabulated in Greenhall and Riley (2003).
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "gyrochain/allan_edf.hpp"
#include "gyrochain/error.hpp"

using namespace gyrochain;

namespace {

// NIST SP 1065 (Riley 2008) Table 5, "Simple approximate edf for overlapping Allan variance",
// typed again from the table, N phase points: independent of src/allan_edf.cpp.
double table5(int alpha, double N, double m) {
  if (alpha == 2) return (N + 1) * (N - 2 * m) / (2 * (N - m));
  if (alpha == 1) return std::exp(std::sqrt(std::log((N - 1) / (2 * m)) * std::log((2 * m + 1) * (N - 1) / 4)));
  if (alpha == 0) return (3 * (N - 1) / (2 * m) - 2 * (N - 2) / N) * (4 * m * m) / (4 * m * m + 5);
  if (alpha == -1) return m == 1 ? 2 * (N - 2) * (N - 2) / (2.3 * N - 4.9) : 5 * N * N / (4 * m * (N + 3 * m));
  return (N - 2) / m * ((N - 1) * (N - 1) - 3 * m * (N - 1) + 4 * m * m) / ((N - 3) * (N - 3));
}

}  // namespace

TEST_CASE("edf_sp1065: every formula of SP 1065 Table 5", "[allan_edf]") {
  for (int alpha = 2; alpha >= -2; --alpha)
    for (std::size_t nx : {9u, 1025u, 100001u})
      for (std::size_t m : {1u, 2u, 3u, 4u, 16u, 100u, 1000u}) {
        if (2 * m >= nx) continue;
        const double want = std::max(1.0, table5(alpha, static_cast<double>(nx), static_cast<double>(m)));
        INFO("alpha " << alpha << " N " << nx << " m " << m);
        CHECK(edf_sp1065(alpha, nx, m) == Approx(want).epsilon(1e-12));
      }
  // The flicker-rate edf at m = 1 is 2(N - 2)^2/(2.3N - 4.9), about 0.87 N: the square that was
  // missing made it 0.87, floored to 1. N = 1025 phase points: 2·1023²/2352.6 = 889.67.
  CHECK(edf_sp1065(-1, 1025, 1) == Approx(2.0 * 1023.0 * 1023.0 / (2.3 * 1025.0 - 4.9)).epsilon(1e-12));
  CHECK(edf_sp1065(-1, 1025, 1) > 800.0);
}

TEST_CASE("edf_greenhall: Table 3, s_z(0) of flicker angle grows as 15.23 + 12 ln m", "[allan_edf]") {
  // Table 3 (d = 2): b0 = 15.23, b1 = 12, given to two decimals.
  for (double m : {100.0, 1000.0, 1e5}) CHECK(detail::greenhall_sz(0.0, m, 1) == Approx(15.23 + 12.0 * std::log(m)).margin(0.005));
}

TEST_CASE("edf_greenhall: the full sums reproduce Table 2's a0 and a1 (d = 2)", "[allan_edf]") {
  // 1/edf = (a0 - a1/r)/r for large r = M/m (Table 2; for alpha = 1 divided by (b0 + b1 ln m)^2).
  // Solve the exact BasicSum at two r (all J = 3m lags, no j_max cut) for a0 and a1.
  struct Row { int alpha; double a0, a1, tol0, tol1; };
  // alpha 1's (790, 410) are given to two figures; the others to three decimals.
  for (const Row row : {Row{0, 2.0 / 3.0, 1.0 / 3.0, 5e-4, 5e-4}, Row{-1, 0.852, 0.375, 5e-4, 5e-4},
                        Row{-2, 1.079, 0.368, 5e-4, 5e-4}, Row{1, 790.0, 410.0, 5.0, 5.0}}) {
    const double m = row.alpha == 1 ? 1000.0 : 100.0, f = row.alpha == 1 ? m : 0.0;  // F = infinity for alpha <= 0
    const auto scaled = [&](double r) {
      const double big_m = r * m;
      const double z0 = row.alpha == 1 ? 1.0 : detail::greenhall_sz(0.0, f, row.alpha);
      return detail::greenhall_basic_sum(3.0 * m, big_m, m, f, row.alpha) / (z0 * z0 * big_m) * r;
    };
    // For alpha = 1 the paper keeps s_z(0)^2 = (b0 + b1 ln m)^2 outside the table: sum/M r = a0 - a1/r.
    const double r1 = 50.0, r2 = 200.0, v1 = scaled(r1), v2 = scaled(r2);
    const double a1 = (v2 - v1) / (1.0 / r1 - 1.0 / r2), a0 = v1 + a1 / r1;
    INFO("alpha " << row.alpha << ": a0 " << a0 << " a1 " << a1);
    CHECK(a0 == Approx(row.a0).margin(row.tol0));
    CHECK(a1 == Approx(row.a1).margin(row.tol1));
  }
  // alpha = 2: a0 = binom(8,4)/binom(4,2)^2 = 35/18, a1 = 1, in 1/edf = (a0 - a1/r)/M.
  const std::size_t nx = 100001, m = 10;
  const double big_m = static_cast<double>(nx - 2 * m), r = big_m / static_cast<double>(m);
  CHECK(edf_greenhall(2, nx, m) == Approx(big_m / (35.0 / 18.0 - 1.0 / r)).epsilon(1e-12));
}

TEST_CASE("edf_greenhall: white rate with point-sampled angle is the exact 2M/3 at m = 1", "[allan_edf]") {
  // m = 1: the M = N - 2 second differences of iid rate samples have lag-1 correlation -1/2, so
  // the sum of their squares has variance 2σ⁴(4M + 2(M - 1)) against a mean 2σ²M, and
  // edf = M/(3/2 - 1/(2M)), about 2M/3, exactly (the F = infinity model).
  // The paper's F = m model (the angle averaged over one sample) gives more, 0.78 M.
  const std::size_t nx = 10001;
  const double big_m = static_cast<double>(nx - 2);
  CHECK(edf_greenhall(0, nx, 1, true) == Approx(big_m / (1.5 - 0.5 / big_m)).epsilon(1e-12));
  CHECK(edf_greenhall(0, nx, 1, false) == Approx(0.7826 * (nx - 2)).epsilon(1e-3));
  // Greenhall and SP 1065 agree for white rate once m is past a few (both about 1.5 N/m).
  CHECK(edf_greenhall(0, 1000001, 1000) == Approx(edf_sp1065(0, 1000001, 1000)).epsilon(0.002));
}

TEST_CASE("edf_greenhall: continuous across the j_max branches, decreasing in m", "[allan_edf]") {
  const std::size_t nx = 1000001;
  for (int alpha = 0; alpha >= -2; --alpha) {
    // m = 33: J = 99 <= 100, the exact sum; m = 34: J = 102, Table 2. With the angle point-sampled
    // (F = infinity) both sides model the same thing; the paper's F = m at m = 33 is 3 % apart.
    CHECK(edf_greenhall(alpha, nx, 34, true) / edf_greenhall(alpha, nx, 33, true) == Approx(33.0 / 34.0).epsilon(0.01));
    CHECK(edf_greenhall(alpha, nx, 34) / edf_greenhall(alpha, nx, 33) == Approx(33.0 / 34.0).epsilon(0.04));
    double prev = 1e300;
    for (std::size_t m = 1; 2 * m < nx; m = m * 3 / 2 + 1) {
      const double e = edf_greenhall(alpha, nx, m, true);
      CHECK(e < prev);
      CHECK(e >= 1.0);
      prev = e;
    }
  }
}

TEST_CASE("edf functions refuse an alpha or m they have no formula for", "[allan_edf]") {
  CHECK_THROWS_WITH(edf_greenhall(3, 101, 1), Catch::Contains("alpha"));
  CHECK_THROWS_WITH(edf_greenhall(-3, 101, 1), Catch::Contains("alpha"));
  CHECK_THROWS_WITH(edf_sp1065(0, 101, 51), Catch::Contains("m"));
  CHECK_NOTHROW(edf_sp1065(0, 101, 50));
  CHECK_THROWS_AS(edf_greenhall(0, 101, 0), InputError);
}

TEST_CASE("noise type names in the gyro's terms", "[allan_edf]") {
  CHECK(noise_type_name(2) == "white angle");
  CHECK(noise_type_term(2) == NoiseTerm::quantization);
  CHECK(!noise_type_term(1));
  CHECK(noise_type_term(0) == NoiseTerm::angle_random_walk);
  CHECK(noise_type_term(-1) == NoiseTerm::bias_instability);
  CHECK(noise_type_term(-2) == NoiseTerm::rate_random_walk);
  CHECK(noise_type_term(-3) == NoiseTerm::rate_ramp);
  CHECK(!noise_type_term(-4));
  CHECK(!noise_type_term(5));
}

TEST_CASE("each IEEE 952 term's letter and noise, and the alpha that names it again", "[allan_edf]") {
  const std::pair<NoiseTerm, const char*> terms[] = {{NoiseTerm::quantization, "Q, white angle"},
                                                     {NoiseTerm::angle_random_walk, "N, white rate"},
                                                     {NoiseTerm::bias_instability, "B, flicker rate"},
                                                     {NoiseTerm::rate_random_walk, "K, random-walk rate"},
                                                     {NoiseTerm::rate_ramp, "R, flicker-walk rate"}};
  for (const auto& [term, name] : terms) {
    CHECK(noise_term_name(term) == name);
    CHECK(std::string(to_string(term)) == std::string(name).substr(0, 1));
    CHECK(noise_type_term(noise_term_alpha(term)) == term);  // the round trip through alpha
  }
}

TEST_CASE("edf_greenhall_mix: one share is edf_greenhall, two blend", "[allan_edf]") {
  const std::size_t nx = 100001;
  for (std::size_t m : {1u, 8u, 33u}) {  // J <= 100: the same sums exactly
    NoiseShares w;
    w.white_rate = 2.0;
    CHECK(edf_greenhall_mix(w, nx, m) == Approx(edf_greenhall(0, nx, m, true)).epsilon(1e-9));
    NoiseShares k;
    k.random_walk_rate = 1.0;
    CHECK(edf_greenhall_mix(k, nx, m) == Approx(edf_greenhall(-2, nx, m, true)).epsilon(1e-9));
    NoiseShares q;
    q.white_angle = 1.0;
    CHECK(edf_greenhall_mix(q, nx, m) == Approx(edf_greenhall(2, nx, m)).epsilon(1e-9));
  }
  // Past 3000 lags (Simpson's rule) against Table 2 (its three decimals): m = 2000, J = 6000.
  NoiseShares f;
  f.flicker_rate = 1.0;
  CHECK(edf_greenhall_mix(f, 10000001, 2000) == Approx(edf_greenhall(-1, 10000001, 2000)).epsilon(2e-3));
  // Equal white and random-walk shares: independent noises of different correlation, so the
  // blend has more degrees of freedom than the walk alone.
  NoiseShares both;
  both.white_rate = 1.0;
  both.random_walk_rate = 1.0;
  const double e = edf_greenhall_mix(both, nx, 16);
  CHECK(e > edf_greenhall(-2, nx, 16, true));
  CHECK_THROWS_WITH(edf_greenhall_mix(NoiseShares{}, nx, 16), Catch::Contains("shares"));
}
