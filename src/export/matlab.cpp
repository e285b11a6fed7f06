// The `matlab` export: a MATLAB script making the Navigation/Sensor Fusion Toolbox's gyroparams
// object (NoiseDensity, BiasInstability, RandomWalk, MeasurementRange, Resolution; docs/
// noise-formats.md, "matlab"), continuous-time figures in rad.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "formats.hpp"
#include "gyrochain/chain.hpp"
#include "gyrochain/transfer.hpp"
#include "gyrochain/usable_range.hpp"
#include "noise_figures.hpp"

namespace gyrochain::detail {

namespace {

std::string matlab(const ExportRequest& r) {
  const NoiseFigures f = noise_figures(r);
  const ChainSummary s = summarize(r.chain);
  // The usable range (Eq. 1.16, as info gives it), its smaller side, and the limit that sets that side.
  const UsableReach reach = usable_reach(s.rated);
  const double range = reach.dps * std::numbers::pi / 180.0;
  const std::string binds = usable_limit_text(s.rated, s.range, r.design().part, reach.upper);
  std::vector<std::string> h = noise_header(r, f, "matlab", "MATLAB (gyroparams)");
  h.push_back("Convention: NoiseDensity = N ((rad/s)/sqrt(Hz)), the Allan deviation at tau = 1 s (the two-sided level;");
  h.push_back("  a one-sided datasheet density n is sqrt(2) N); BiasInstability = B (rad/s), the flat level / 0.664;");
  h.push_back("  RandomWalk = K ((rad/s)*sqrt(Hz)).");
  h.push_back(fmt::format("MeasurementRange is the design's usable range, the smaller side: {:.6g} deg/s, set by {}.", reach.dps,
                          binds));
  h.push_back("Not confirmed: whether imuSensor takes N or the datasheet's one-sided n = sqrt(2) N (docs/noise-formats.md:");
  h.push_back("  MathWorks' Allan-variance example sets N; a MathWorks answer says the datasheet's density). For n, multiply");
  h.push_back("  NoiseDensity by sqrt(2).");
  if (!f.bias_rad) h.push_back("BiasInstability is left at its default: B is not known (" + f.why_no_bias + ").");
  if (!f.rrw_rad) h.push_back("RandomWalk is left at its default: K is not known (" + f.why_no_rrw + ").");
  std::string m = commented(h, "%");
  std::vector<std::string> args;
  args.push_back(fmt::format("'MeasurementRange', {}", num(range)));
  if (f.lsb_rad) args.push_back(fmt::format("'Resolution', {}", num(*f.lsb_rad)));
  args.push_back(fmt::format("'NoiseDensity', {}", num(f.arw_rad)));
  if (f.bias_rad) args.push_back(fmt::format("'BiasInstability', {}", num(*f.bias_rad)));
  if (f.rrw_rad) args.push_back(fmt::format("'RandomWalk', {}", num(*f.rrw_rad)));
  m += "params = gyroparams( ...\n";
  for (std::size_t i = 0; i < args.size(); ++i) m += "    " + args[i] + (i + 1 < args.size() ? ", ...\n" : ");\n");
  return m;
}

}  // namespace

ExportFormat matlab_format() {
  return {"matlab", "MATLAB gyroparams script: NoiseDensity, BiasInstability, RandomWalk (rad), MeasurementRange", ".m", {},
          matlab};
}

}  // namespace gyrochain::detail
