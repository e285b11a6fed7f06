// The `bom-csv` export: a purchasing bill of materials, RFC 4180 CSV in UTF-8, one row per group
// of identical parts (docs/file-formats.md, "bom-csv").
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "footprint.hpp"
#include "formats.hpp"
#include "gyrochain/bom.hpp"
#include "gyrochain/eseries.hpp"
#include "gyrochain/error.hpp"

namespace gyrochain::detail {

namespace {

// RFC 4180: a field holding a comma, a double quote or a line break is quoted, its quotes doubled.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string percent_text(double tolerance) {
  return tolerance > 0.0 ? fmt::format("±{:g}%", tolerance * 100.0) : std::string();
}

struct Row {
  std::vector<std::string> designators;
  std::string value, description, manufacturer, mpn, package, tolerance, voltage, dielectric, series;
  bool same_part(const Row& o) const {
    return value == o.value && description == o.description && manufacturer == o.manufacturer && mpn == o.mpn &&
           package == o.package && tolerance == o.tolerance && voltage == o.voltage && dielectric == o.dielectric &&
           series == o.series;
  }
};

// The series asked for (the params, as a requirements file's "series"), or the BOM's series of the
// part's tolerance; a value outside the series asked for says so.
std::string series_text(const BomLine& b, const std::optional<ESeries>& asked) {
  if (!b.tolerance_given) return "none: its data sheet gives no tolerance";
  if (!asked || b.support)  // a support part's series is its tolerance's, as in design's BOM
    return b.series ? to_string(*b.series) : std::string("none (value in no E series)");
  const ESeriesBracket br = eseries_bracket(b.value, *asked);
  const std::string name = to_string(*asked);
  return br.below == br.above ? name : name + " asked; " + b.value_text + " is not in it";
}

// The series asked for: the param, else the design file's "series" (the requirements' that `design`
// made it from), else none.
std::optional<ESeries> asked_series(const ExportRequest& r, const std::string& name) {
  const auto it = r.params.find(name);
  if (it == r.params.end()) {
    if (!r.design().series) return std::nullopt;
    return name == "series.resistor" ? r.design().series->resistor : r.design().series->capacitor;
  }
  try {
    return parse_eseries(it->second);
  } catch (const InputError& e) {
    throw InputError("param", name + "=" + it->second + ": " + e.what());
  }
}

constexpr const char* no_mpn = "none chosen: any part meeting Value, Tolerance, Voltage";

Row row_of(const BomLine& b, const ExportRequest& r, const std::optional<ESeries>& res, const std::optional<ESeries>& cap,
           const std::string& size) {
  const Design& d = r.design();
  const std::string rating = fmt::format("≥{:g} V", d.vratio_v ? std::max(*d.vratio_v, d.part.supply_v) : d.part.supply_v);
  Row row{{b.ref}, b.value_text, "", "", no_mpn, footprint_of(b, d, size).package,
          b.tolerance_given ? percent_text(b.tolerance) : "not given", "", "", ""};
  if (b.kind == BomKind::gyro) {
    row.description = fmt::format("yaw rate gyroscope, ±{:g} °/s, {:g} mV/(°/s), {:g} V supply", d.part.range_dps,
                                  d.part.sensitivity_v_per_dps * 1e3, d.part.supply_v);
    row.manufacturer = d.part.model.rfind("ADXRS", 0) == 0 ? "Analog Devices" : "not given in the part file";
    row.mpn = "none chosen: the ordering code of " + d.part.model + " (package, grade) from its data sheet";
  } else if (b.kind == BomKind::resistor) {
    row.description = "resistor";
    row.voltage = rating;
    row.series = series_text(b, res);
  } else if (b.kind == BomKind::capacitor) {
    row.description = "capacitor";
    row.voltage = b.voltage_text;  // the library's wording: the rating to buy, a pin above the supply its reason
    row.dielectric = b.dielectric ? to_string(*b.dielectric) : "not specified";
    row.series = series_text(b, cap);
  } else if (b.kind == BomKind::opamp && !b.mpn.empty()) {
    row.description = "op-amp, " + b.value_text;
    row.value = b.mpn;
    row.mpn = b.mpn;
    row.manufacturer = b.manufacturer.empty() ? "not in the catalogue" : b.manufacturer;
  } else if (b.kind == BomKind::opamp) {
    row.description = "op-amp, " + b.value_text + " or better (the model's figures, not a part)";
    row.value = "op-amp";
    row.mpn = "none chosen: any op-amp meeting the Description on the design's supply";
  } else if (b.kind == BomKind::connection) {  // a pin to tie or drive: the row says how, nothing to buy
    row.value = "no part";
    row.description = "connection: " + b.role;
    row.mpn = "none chosen: nothing to buy";
  } else if (b.kind == BomKind::note) {
    row.value = b.value_text;
    row.description = b.role;
    row.mpn = "none chosen: see Description";
  } else {
    // Sources and gain blocks are ideal elements of the model: the row says what to build.
    row.description = std::string(to_string(b.kind)) + ", " + b.value_text + ": an ideal element of the model, build it from real parts";
  }
  return row;
}

std::string bom_csv(const ExportRequest& r) {
  const std::optional<ESeries> res = asked_series(r, "series.resistor"), cap = asked_series(r, "series.capacitor");
  const std::string size = passive_size(r);
  std::vector<Row> rows;
  for (const BomLine& b : bill_of_materials(r.design())) {
    Row row = row_of(b, r, res, cap, size);
    bool grouped = false;
    for (Row& g : rows)
      if (g.same_part(row)) {
        g.designators.push_back(b.ref);
        grouped = true;
        break;
      }
    if (!grouped) rows.push_back(std::move(row));
  }
  std::string out = "Designator,Quantity,Value,Description,Manufacturer,MPN,Package,Tolerance,Voltage,Dielectric,Series\r\n";
  for (const Row& row : rows) {
    std::string refs;
    for (const std::string& ref : row.designators) refs += (refs.empty() ? "" : ",") + ref;
    for (const std::string& f : {refs, std::to_string(row.designators.size()), row.value, row.description,
                                 row.manufacturer, row.mpn, row.package, row.tolerance, row.voltage, row.dielectric})
      out += csv_field(f) + ",";
    out += csv_field(row.series) + "\r\n";
  }
  return out;
}

}  // namespace

ExportFormat bom_csv_format() {
  return {"bom-csv",
          "purchasing BOM, RFC 4180 CSV (UTF-8): identical parts grouped, quantities, MPN, tolerance, series",
          ".csv",
          {{"series.resistor", "the E series asked for the resistors (E6 ... E192); default: the design file's \"series\", "
                              "else each part's tolerance's"},
           {"series.capacitor", "the E series asked for the capacitors; default: the design file's \"series\", else each "
                               "part's tolerance's"},
           package_parameter()},
          bom_csv};
}

}  // namespace gyrochain::detail
