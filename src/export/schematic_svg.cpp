// The `schematic-svg` export: the design's schematic drawn from its layout (schematic.hpp).
#include "formats.hpp"
#include "gyrochain/schematic.hpp"

namespace gyrochain::detail {

ExportFormat schematic_svg_format() {
  return {"schematic-svg",
          "the schematic as SVG: the gyro block with its pins, every component with designator and value, the ADC node marked",
          ".svg", {}, [](const ExportRequest& r) { return schematic_svg(r.design()); }};
}

}  // namespace gyrochain::detail
