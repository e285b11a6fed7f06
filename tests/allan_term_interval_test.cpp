// The noise terms' intervals (theory Eq. 6.13a) by a seeded Monte Carlo: white rate noise of known
// N plus a rate random walk of known K, analysed on octaves; the share of records whose N
// interval holds the true N.
#include <cmath>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "gyrochain/allan.hpp"

using namespace gyrochain;

namespace {

struct TermCoverage {
  int records = 0, identified = 0, held = 0;
};

TermCoverage arw_coverage(int records, std::size_t n, std::uint64_t seed) {
  const double fs = 100.0, arw = 0.02, rrw = 2e-4;
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  TermCoverage c;
  std::vector<double> y(n);
  for (int r = 0; r < records; ++r) {
    double walk = 0.0;
    for (double& v : y) {
      walk += rrw / std::sqrt(fs) * g(gen);
      v = arw * std::sqrt(fs) * g(gen) + walk;
    }
    const AllanResult a = allan_deviation(y, fs);
    ++c.records;
    if (!a.arw_term.value) continue;
    ++c.identified;
    c.held += *a.arw_term.low <= arw && arw <= *a.arw_term.high;
  }
  return c;
}

}  // namespace

// Before Eq. 6.13a (the fit's standard error alone) 54 of 100 records held N; the one-sigma level
// is 68.3 %, and the best-point rule is conservative, so at least 62 % and at most 90 %.
TEST_CASE("N's interval holds the true N in about 68 % of records, or more", "[.][montecarlo][allan]") {
  const TermCoverage c = arw_coverage(300, 100000, 28);
  const double share = static_cast<double>(c.held) / c.identified;
  INFO(c.held << " of " << c.identified << " identified (" << c.records << " records)");
  CHECK(c.identified == c.records);
  CHECK(share >= 0.62);
  CHECK(share <= 0.90);
  WARN("N interval coverage " << share << " (" << c.held << " of " << c.identified << ")");
}
