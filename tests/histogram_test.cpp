// Equal-width histograms: bin edges from the sample's min to max, the maximum in the last bin,
// counts summing to the sample, a constant sample, and a bad bin count.
#include <catch2/catch.hpp>

#include "gyrochain/error.hpp"
#include "gyrochain/histogram.hpp"

using namespace gyrochain;

TEST_CASE("histogram: 4 bins over 0..8, the maximum in the last bin", "[histogram]") {
  const Histogram h = histogram({0.0, 1.0, 2.5, 3.9, 4.0, 6.0, 8.0, 7.99}, 4);
  CHECK(h.lo == 0.0);
  CHECK(h.width == 2.0);
  REQUIRE(h.counts.size() == 4);
  CHECK(h.counts[0] == 2);  // 0, 1
  CHECK(h.counts[1] == 2);  // 2.5, 3.9
  CHECK(h.counts[2] == 1);  // 4
  CHECK(h.counts[3] == 3);  // 6, 7.99, 8 (the maximum belongs to the last bin)
  REQUIRE(h.centre.size() == 4);
  CHECK(h.centre[0] == 1.0);
  CHECK(h.centre[3] == 7.0);
}

TEST_CASE("histogram: a negative range, counts sum to the sample", "[histogram]") {
  std::vector<double> v;
  for (int i = 0; i < 1000; ++i) v.push_back(-3.0 + 0.001 * i * i / 1000.0);
  const Histogram h = histogram(v, 40);
  long long sum = 0;
  for (long long c : h.counts) sum += c;
  CHECK(sum == 1000);
  CHECK(h.lo == -3.0);
  CHECK(h.lo + 40 * h.width == Approx(v.back()).epsilon(1e-12));
  CHECK(h.counts.front() > h.counts.back());  // the sample crowds near its start (i^2 spacing)
}

TEST_CASE("histogram: a constant sample has narrow bins, an empty one zero counts", "[histogram]") {
  const Histogram c = histogram({2.0, 2.0, 2.0}, 5);
  CHECK(c.lo == 2.0);
  CHECK(c.width == Approx(2e-9));
  CHECK(c.counts[0] == 3);
  const Histogram z = histogram({0.0, 0.0}, 3);
  CHECK(z.width == 1e-300);
  CHECK(z.counts[0] == 2);
  const Histogram e = histogram({}, 3);
  CHECK(e.counts == std::vector<long long>{0, 0, 0});
  CHECK(e.lo == 0.0);
}

TEST_CASE("histogram: fewer than one bin is refused naming bins", "[histogram]") {
  try {
    (void)histogram({1.0}, 0);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.parameter() == "bins");
  }
}
