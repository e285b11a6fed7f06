// The names a design's overrides (`--set NAME=VALUE`, design.hpp's DesignOverride) take, asked
// without applying any: `gyrochain export --set` sends a design's name to the design and a
// format's figure to the format (present::export_sets). Implemented in src/design_override.cpp.
#pragma once

#include <string>

#include "gyrochain/design.hpp"

namespace gyrochain {

/// Whether NAME (any case) is one the overrides of `design` take, rather than refuse as unknown:
/// the support components, output, vratio_v, opamp_supply_v, adc.KEY, table.KEY, part.KEY and
/// the names of its element table (its stages' elements). The same rule load_design_with applies.
bool is_override_name(const Design& design, const std::string& name);

/// The names the overrides of `design` take, as the refusal of an unknown NAME lists them.
std::string override_names(const Design& design);

}  // namespace gyrochain
