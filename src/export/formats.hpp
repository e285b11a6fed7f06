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
/// The navigation noise formats (docs/noise-formats.md), one file each in src/export/.
ExportFormat kalibr_format();
ExportFormat openvins_format();
ExportFormat vins_format();
ExportFormat px4_format();
ExportFormat ardupilot_format();
ExportFormat gazebo_format();
ExportFormat gnss_ins_sim_format();
ExportFormat matlab_format();
ExportFormat gtsam_format();
ExportFormat ros_imu_format();
struct NoiseFigures;
/// Kalibr's imu.yaml keys (src/export/kalibr.cpp), each line after `indent`; shared by openvins.
std::string kalibr_imu_yaml_body(const ExportRequest& r, const NoiseFigures& f, const std::string& format,
                                 const std::string& indent);
/// Kalibr's convention lines and params, shared by openvins.
std::vector<std::string> kalibr_convention();
std::vector<ExportParameter> kalibr_parameters();
/// kicad-sch (src/export/kicad_sch.cpp).
ExportFormat kicad_sch_format();
/// The subcircuit's name, "gyrochain_" and the design's name in lower case.
std::string spice_subckt_name(const Design& design);
/// Its ports in order: rate, the output node, rateout (when not the output), the ground.
std::vector<std::string> spice_subckt_ports(const Chain& chain);
/// A subcircuit of the spice-subckt library that one kicad-sch symbol names in its Spice_Model
/// (docs/file-formats.md, "kicad-sch"): the part alone (ref "U1", the gyro's model with the rate
/// as its parameter rate_dps) or one stage element that is not a resistor, a capacitor or a
/// plain source (op-amps, controlled sources).
struct SheetModel {
  std::string ref;                 ///< the designator
  std::string model;               ///< the subcircuit's name
  std::vector<std::string> nodes;  ///< the chain node of each port, in the subcircuit's order ("gnd" = ground)
};
/// The sheet's subcircuits, U1 first. A stage source driven by the rate has none (its symbol is
/// left out of the simulation).
std::vector<SheetModel> spice_sheet_models(const Chain& chain);
/// The file name the kicad-sch symbols' Spice_Lib_File give: the subcircuit's name and ".lib".
std::string spice_lib_file_name(const Design& design);

}  // namespace gyrochain::detail
