// Internal: Eq. 7.3's COUT solve handing back the chain of its answer (designer.cpp), for the
// synthesis's filter search (synthesis_filter.cpp), which reads that chain's attenuation and lag:
// the solver's last evaluation is that chain, so it is not derived a second time.
#pragma once

#include <optional>

#include "gyrochain/chain.hpp"
#include "gyrochain/design.hpp"

namespace gyrochain::detail {

struct SolvedCout {
  double cout_f = 0.0;
  Chain chain;  // make_chain of the design with COUT = cout_f
};

/// solve_cout (designer.hpp), with the chain at the COUT found.
std::optional<SolvedCout> solve_cout_chain(const Design& design, double target_hz, double ln_tol);

}  // namespace gyrochain::detail
