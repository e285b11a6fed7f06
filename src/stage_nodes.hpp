// Internal: the checks of a design's stage nodes against the part and the rest of its netlist (make_chain).
#pragma once

#include <string>

#include "gyrochain/design.hpp"
#include "gyrochain/netlist.hpp"

namespace gyrochain::detail {

/// Refuse a stage on a node of the part's own, inside it: a node of its core or of its file's
/// "elements" that is none of its pins' nodes, none of the rails (gnd, vs, vref) and none of the
/// core's "rail_nodes" (RNULL's rail). The design's stages share the node names, so a stage on one
/// would join the part's inside unseen (designs/README.md, "Topology").
/// @throws InputError naming the design file, the stage's nodes, the stage and node, and the
///         part's row on it and where that row was read.
void refuse_internal_node_clash(const Design& design);

/// Refuse a stage terminal on a node that nothing else in `net` (the part, its support
/// components, the other stages) touches, that is not a rail (gnd, vs, vref) and not the
/// design's output: such a stage hangs in the air (a typo'd node name), and an analysis of it
/// would answer for a chain the user did not mean ("no -3 dB point"). `where` names the design
/// file in the message.
/// @throws InputError naming the file, the stage's node field, the stage and node, and the
///         chain's nodes it may use.
void refuse_dangling_stage_nodes(const Design& design, const Netlist& net, const std::string& where);

}  // namespace gyrochain::detail
