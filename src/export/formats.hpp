// The export formats' writers, one per file in src/export/, listed by export_formats()
// (src/export/registry.cpp). Internal to the core.
#pragma once

#include <string>
#include <vector>

#include "gyrochain/export.hpp"

namespace gyrochain::detail {

/// bom-csv (src/export/bom_csv.cpp).
ExportFormat bom_csv_format();
/// c-header (src/export/c_header.cpp).
ExportFormat c_header_format();
/// spice-subckt (src/export/spice_subckt.cpp).
ExportFormat spice_subckt_format();
/// schematic-svg (src/export/schematic_svg.cpp).
ExportFormat schematic_svg_format();
/// kicad-sch (src/export/kicad_sch.cpp).
ExportFormat kicad_sch_format();
/// The subcircuit's name, "gyrochain_" and the design's name in lower case.
std::string spice_subckt_name(const Design& design);
/// Its ports in order: rate, the output node, rateout (when not the output), the ground.
std::vector<std::string> spice_subckt_ports(const Design& design);

}  // namespace gyrochain::detail
