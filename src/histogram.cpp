// Equal-width histograms (histogram.hpp).
#include "gyrochain/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "gyrochain/error.hpp"

namespace gyrochain {

Histogram histogram(const std::vector<double>& v, int bins) {
  if (bins < 1) throw InputError("bins", "must be at least 1, got " + std::to_string(bins));
  Histogram h;
  h.counts.assign(static_cast<std::size_t>(bins), 0);
  if (!v.empty()) {
    const auto [mn, mx] = std::minmax_element(v.begin(), v.end());
    h.lo = *mn;
    const double span = *mx - *mn;
    // All values equal: a bin narrow against the value, but never 0 (the division below).
    h.width = span > 0.0 ? span / bins : std::max(std::fabs(*mn) * 1e-9, 1e-300);
    for (double x : v) {
      auto k = static_cast<long long>((x - h.lo) / h.width);
      k = std::clamp<long long>(k, 0, bins - 1);
      ++h.counts[static_cast<std::size_t>(k)];
    }
  }
  for (int b = 0; b < bins; ++b) h.centre.push_back(h.lo + (b + 0.5) * h.width);
  return h;
}

}  // namespace gyrochain
