// Internal: Eq. 7.3's COUT solve handing back the chain of its answer (designer.cpp), for the
// synthesis's filter search (synthesis_filter.cpp), which reads that chain's attenuation and lag:
// the solver's last evaluation is that chain, so it is not derived a second time; and the part of
// design_cout that the synthesis's COUT pick reads.
#pragma once

#include <optional>
#include <vector>

#include "gyrochain/chain.hpp"
#include "gyrochain/design.hpp"
#include "gyrochain/designer.hpp"

namespace gyrochain::detail {

struct SolvedCout {
  double cout_f = 0.0;
  Chain chain;  // make_chain of the design with COUT = cout_f
};

/// solve_cout (designer.hpp), with the chain at the COUT found.
std::optional<SolvedCout> solve_cout_chain(const Design& design, double target_hz, double ln_tol);

/// What the synthesis's COUT pick (Eq. 9.16) reads of design_cout: the exact COUT and the two
/// parts of `series` beside it with their bandwidths, without design_cout's other series, noise
/// figures, warnings or refusal message (the largest CMID, a solve of its own). nullopt where
/// design_cout refuses the target as unreachable (Eq. 7.4) or not positive and finite.
struct CoutParts {
  double cout_exact_f = 0.0;
  std::vector<CoutCandidate> candidates;  ///< as design_cout's of `series`: noise_rms_dps not set
};
std::optional<CoutParts> cout_parts(const Design& design, double target_hz, ESeries series);

}  // namespace gyrochain::detail
