// Internal: the check of a design's stage nodes against the rest of its netlist (make_chain).
#pragma once

#include <string>

#include "gyrochain/design.hpp"
#include "gyrochain/netlist.hpp"

namespace gyrochain::detail {

/// Refuse a stage terminal on a node that nothing else in `net` (the part, its support
/// components, the other stages) touches, that is not a rail (gnd, vs, vref) and not the
/// design's output: such a stage hangs in the air (a typo'd node name), and an analysis of it
/// would answer for a chain the user did not mean ("no -3 dB point"). `where` names the design
/// file in the message.
/// @throws InputError naming the file, the stage's node field, the stage and node, and the
///         chain's nodes it may use.
void refuse_dangling_stage_nodes(const Design& design, const Netlist& net, const std::string& where);

}  // namespace gyrochain::detail
