// Equal-width histograms of a sample: the tolerance run's trials as the report
// (report.hpp, tolerance_histograms) and the page (src/web/bindings.cpp `tolerance`) draw them.
#pragma once

#include <vector>

namespace gyrochain {

/// A histogram of equal-width bins from the sample's minimum to its maximum.
struct Histogram {
  double lo = 0.0;                ///< lower edge of the first bin, the sample's minimum (units of the values)
  double width = 0.0;             ///< bin width (units of the values); lo + bins * width is the maximum
  std::vector<double> centre;     ///< bin centres lo + (i + 0.5) width
  std::vector<long long> counts;  ///< values in each bin, [lo + i width, lo + (i + 1) width); the maximum in the last
};

/// The bins a tolerance figure's trials are drawn in, by the report and the page alike.
inline constexpr int tolerance_histogram_bins = 40;

/// `bins` equal-width bins over [min, max] of `values`. A sample whose values are all equal gets
/// bins of width 1e-9 of the value (1e-300 at 0), so that every bin has a width; an empty sample
/// gets zero counts from lo = 0.
/// @throws InputError naming "bins" when bins < 1.
Histogram histogram(const std::vector<double>& values, int bins);

}  // namespace gyrochain
