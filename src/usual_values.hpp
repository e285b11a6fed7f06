// The usual ranges of the support components (designs/README.md, "Usual values"), shared by the
// plausibility checks (design_checks.cpp) and the COUT designer (designer.cpp).
#pragma once

namespace gyrochain::detail {

/// The smallest CMID of its usual range, in farads: unusual_values warns below it, and the COUT
/// designer suggests no smaller CMID (design_cout).
double usual_cmid_min_f() noexcept;

/// The smallest COUT of its usual range, in farads: unusual_values warns below it, and the COUT
/// designer warns when the COUT it finds is smaller (design_cout).
double usual_cout_min_f() noexcept;

}  // namespace gyrochain::detail
