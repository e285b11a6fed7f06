// The registry of export formats and the checks every request passes before a format sees it.
#include <cctype>
#include <cmath>

#include "formats.hpp"
#include "gyrochain/chain.hpp"
#include "gyrochain/error.hpp"

namespace gyrochain {

const Design& ExportRequest::design() const { return chain.design(); }

const std::vector<ExportFormat>& export_formats() {
  // One entry per file in src/export/; --list prints them in this order.
  static const std::vector<ExportFormat> formats = {
      detail::bom_csv_format(),
      detail::c_header_format(),
      detail::spice_subckt_format(),
      detail::schematic_svg_format(),
      detail::kalibr_format(),
      detail::openvins_format(),
      detail::vins_format(),
      detail::px4_format(),
      detail::ardupilot_format(),
      detail::gazebo_format(),
      detail::gnss_ins_sim_format(),
      detail::matlab_format(),
      detail::gtsam_format(),
      detail::ros_imu_format(),
      detail::kicad_sch_format(),
  };
  return formats;
}

const ExportFormat& export_format(const std::string& name) {
  std::string names;
  for (const ExportFormat& f : export_formats()) {
    if (f.name == name) return f;
    names += (names.empty() ? "" : ", ") + f.name;
  }
  throw InputError("format", "no export format \"" + name + "\" (one of: " + names + ")");
}

namespace {

// "YYYY-MM-DD" with a month 01-12 and a day 01-31.
bool iso_date(const std::string& d) {
  if (d.size() != 10 || d[4] != '-' || d[7] != '-') return false;
  for (std::size_t i : {0u, 1u, 2u, 3u, 5u, 6u, 8u, 9u})
    if (!std::isdigit(static_cast<unsigned char>(d[i]))) return false;
  const int month = std::stoi(d.substr(5, 2)), day = std::stoi(d.substr(8, 2));
  return month >= 1 && month <= 12 && day >= 1 && day <= 31;
}

}  // namespace

std::string export_text(const std::string& format, const ExportRequest& request) {
  const ExportFormat& f = export_format(format);
  if (!std::isfinite(request.inflate) || !(request.inflate > 0.0))
    throw InputError("inflate", "must be a finite factor > 0, got " + format_shortest(request.inflate));
  if (!iso_date(request.date))
    throw InputError("date", "must be YYYY-MM-DD, got \"" + request.date + "\"");
  for (const auto& [name, value] : request.params) {
    bool known = false;
    std::string names;
    for (const ExportParameter& p : f.parameters) {
      known = known || p.name == name;
      names += (names.empty() ? "" : ", ") + p.name;
    }
    if (!known)
      throw InputError("param", name + "=" + value + ": the format " + f.name + " takes " +
                                    (names.empty() ? std::string("no params") : "only " + names));
  }
  return f.write(request);
}

std::optional<double> export_param_number(const ExportRequest& request, const std::string& name, Unit unit) {
  const auto it = request.params.find(name);
  if (it == request.params.end()) return std::nullopt;
  try {
    return parse_value(it->second, unit);
  } catch (const InputError& e) {
    throw InputError("param", name + "=" + it->second + ": " + e.what());
  }
}

}  // namespace gyrochain
