// The schematic of a design: a ladder layout of its external components and stages (one row per
// net, one column per component, left to right in the design's order) beside the gyro's block,
// and that layout drawn as SVG (docs/file-formats.md, "schematic-svg").
#pragma once

#include <string>
#include <vector>

#include "gyrochain/design.hpp"

namespace gyrochain {

/// One net of the schematic: a horizontal row.
struct SchematicNet {
  std::string node;  ///< the netlist's node name ("sumj", "rateout", "gnd", ...)
  double y = 0.0;    ///< the row's height in the drawing (px)
  double x_min = 0.0, x_max = 0.0;  ///< the row's wire runs between these (px)
};

/// What a schematic component is, which decides its symbol.
enum class SchematicKind { resistor, capacitor, voltage_source, current_source, opamp, controlled_source, gyro };

/// "resistor", "capacitor", "voltage source", "current source", "op-amp", "controlled source", "gyro"
/// (the KiCad sheet's value text of a block without one).
const char* to_string(SchematicKind kind);

/// One component of the schematic: a column of its own.
struct SchematicPart {
  std::string ref;    ///< designator, "COUT", "RAA", "U1"
  SchematicKind kind = SchematicKind::resistor;
  std::string value;  ///< value text, "22 nF"
  double x = 0.0;     ///< the column (px)
  std::vector<std::string> pins;  ///< pin names, in the order of `nodes`
  std::vector<std::string> nodes; ///< the net each pin connects to
};

/// The layout: the gyro's block (its pins on the nets they drive), the components, the nets.
struct SchematicLayout {
  double width = 0.0, height = 0.0;  ///< the drawing's size (px)
  SchematicPart gyro;                ///< U1: its pins (CMID, SUMJ, RATEOUT, GND) and their nets
  /// Per gyro pin: the package's balls on its net from the part's pin table ("1B 2A"; an
  /// unconfirmed ball ends in "?"), "" for a part file without a pin table.
  std::vector<std::string> gyro_balls;
  double gyro_x = 0.0, gyro_width = 0.0;  ///< the block's left edge and width (px)
  std::vector<SchematicPart> parts;  ///< external components, then the stages in order
  std::vector<SchematicNet> nets;    ///< gyro pins' nets first, then the stages', ground last
  std::string output_node;           ///< the design's output node, marked at its row's right end
  double output_x = 0.0;             ///< the output's arrow's left end, clear of its net's name (px)
  bool adc = false;                  ///< the output goes to the design's ADC
};

/// The layout of a design's schematic.
SchematicLayout schematic_layout(const Design& design);

/// The layout drawn as a standalone SVG 1.1 document (UTF-8, a final newline): the gyro block with
/// its pins, every component with its designator and value, each net's name, and the output node
/// marked "ADC" (or "OUT" without an ADC).
std::string schematic_svg(const Design& design);

}  // namespace gyrochain
