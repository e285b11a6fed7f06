// The `kicad-sch` export: the design's schematic as a KiCad 6 schematic (the S-expression format
// KiCad 6.0 writes, version 20211123), drawn from the same ladder layout as the SVG (schematic.hpp):
// nets are rows of wire, components are columns whose pins reach their rows by vertical wires.
// Self-contained: every symbol is in its lib_symbols, the gyro's with the part file's pin table.
// Every connection is at a wire's end (rows are split at each attachment), so the nets do not
// depend on how a reader treats a wire that ends on another's middle (docs/file-formats.md).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>

#include <fmt/format.h>

#include "footprint.hpp"
#include "formats.hpp"
#include "gyrochain/bom.hpp"
#include "gyrochain/schematic.hpp"
#include "../text_extent.hpp"

namespace gyrochain::detail {

namespace {

constexpr double grid = 2.54;            // mm; every connection point is on the 1.27 mm grid
constexpr double row_pitch = 4 * grid;   // between nets
constexpr double x0 = 40 * grid, y0 = 12 * grid;  // the first row and the rows' left end (the gyro's pins)
constexpr double text_size = 1.27;       // mm, every text of the sheet
constexpr double field_dx = 3.81;        // a symbol's Reference and Value start this far right of its x
// Between two columns: at least 8 grid, more when the left one's text would come nearer than
// `text_clearance` to the right one's symbol; a step of KiCad's 50-mil grid.
constexpr double min_column_pitch = 8 * grid, text_clearance = 1.27, pitch_step = 1.27;
// A global label's outline reaches this much of the text size, plus the pen, beyond its text
// (KiCad 6's default label size ratio, SCH_GLOBALLABEL's box expansion).
constexpr double global_label_box = 0.375;

std::string q(const std::string& s) {  // a quoted S-expression string
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (c == '\n') {
      o += "\\n";
      continue;
    }
    o += c;
  }
  return o + "\"";
}

std::string mm(double v) {  // KiCad writes up to 4 decimals; -0 as 0
  const double r = std::round(v * 1e4) / 1e4;
  return format_shortest(r == 0.0 ? 0.0 : r);
}

// Deterministic UUIDs: the same design gives the same file (docs/examples is checked byte for byte).
class Uuids {
 public:
  explicit Uuids(const std::string& seed) {
    for (char c : seed) h_ = (h_ ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  }
  std::string next() {
    auto mix = [](std::uint64_t x) {
      x ^= x >> 33;
      x *= 0xff51afd7ed558ccdull;
      x ^= x >> 33;
      x *= 0xc4ceb9fe1a85ec53ull;
      return x ^ (x >> 33);
    };
    const std::uint64_t a = mix(h_ + 2 * n_), b = mix(h_ + 2 * n_ + 1);
    ++n_;
    return fmt::format("{:08x}-{:04x}-4{:03x}-{:04x}-{:012x}", a >> 32, (a >> 16) & 0xffff, a & 0xfff,
                       0x8000 | ((b >> 48) & 0x3fff), b & 0xffffffffffffull);
  }

 private:
  std::uint64_t h_ = 14695981039346656037ull, n_ = 0;
};

std::string font(bool hide = false, const char* justify = nullptr) {
  std::string s = fmt::format("(effects (font (size {0} {0}))", mm(text_size));
  if (justify) s += fmt::format(" (justify {})", justify);
  return s + (hide ? " hide)" : ")");
}

std::string lib_property(const char* name, const std::string& value, int id, double x, double y, bool hide,
                         int angle = 0) {
  return fmt::format("      (property {} {} (id {}) (at {} {} {})\n        {}\n      )\n", q(name), q(value), id, mm(x),
                     mm(y), angle, font(hide));
}

std::string pin(const char* type, double x, double y, int angle, double length, const std::string& name,
                const std::string& number, bool hide_name = false) {
  return fmt::format("        (pin {} line (at {} {} {}) (length {}){}\n          (name {} {})\n          (number {} {})\n        )\n",
                     type, mm(x), mm(y), angle, mm(length), hide_name ? " hide" : "", q(name), font(), q(number), font());
}

std::string stroke() { return "(stroke (width 0) (type default) (color 0 0 0 0))"; }

// One library symbol: its fields, its graphics (unit 0) and its pins (unit 1).
std::string lib_symbol(const std::string& id, const std::string& ref_prefix, const std::string& graphics,
                       const std::string& pins, bool pin_numbers = false) {
  const std::string name = id.substr(id.find(':') + 1);
  return fmt::format("    (symbol {}{} (in_bom yes) (on_board yes)\n", q(id), pin_numbers ? "" : " (pin_numbers hide)") +
         lib_property("Reference", ref_prefix, 0, 2.54, 0, false) + lib_property("Value", name, 1, 2.54, -2.54, false) +
         lib_property("Footprint", "", 2, 0, 0, true) + lib_property("Datasheet", "", 3, 0, 0, true) +
         fmt::format("      (symbol {}\n{}      )\n      (symbol {}\n{}      )\n    )\n", q(name + "_0_1"), graphics,
                     q(name + "_1_1"), pins);
}

std::string rect(double x0_, double y0_, double x1, double y1, const char* fill = "none") {
  return fmt::format("        (rectangle (start {} {}) (end {} {})\n          {}\n          (fill (type {}))\n        )\n",
                     mm(x0_), mm(y0_), mm(x1), mm(y1), stroke(), fill);
}

std::string polyline(const std::vector<std::pair<double, double>>& pts, const char* fill = "none") {
  std::string s = "        (polyline\n          (pts";
  for (const auto& [x, y] : pts) s += fmt::format(" (xy {} {})", mm(x), mm(y));
  return s + fmt::format(")\n          {}\n          (fill (type {}))\n        )\n", stroke(), fill);
}

std::string circle(double x, double y, double r) {
  return fmt::format("        (circle (center {} {}) (radius {})\n          {}\n          (fill (type background))\n        )\n",
                     mm(x), mm(y), mm(r), stroke());
}

// A two-pin part drawn vertically: pin 1 on top at (0, 3.81), pin 2 below at (0, -3.81); its
// body reaches two_pin_half_width either side.
double two_pin_half_width(SchematicKind kind) {
  return kind == SchematicKind::resistor ? 1.016 : kind == SchematicKind::capacitor ? 2.032 : 2.54;
}

std::string two_pin_symbol(const std::string& id, const std::string& prefix, SchematicKind kind) {
  std::string g;
  double len = 1.27;
  const double h = two_pin_half_width(kind);
  if (kind == SchematicKind::resistor) {
    g = rect(-h, -2.54, h, 2.54);
  } else if (kind == SchematicKind::capacitor) {
    g = polyline({{-h, -0.762}, {h, -0.762}}) + polyline({{-h, 0.762}, {h, 0.762}});
    len = 3.048;
  } else {  // a source: a circle, + at pin 1
    g = circle(0, 0, h) + polyline({{0, 0.508}, {0, 1.524}}) + polyline({{-0.508, 1.016}, {0.508, 1.016}});
  }
  const char* type = "passive";
  return lib_symbol(id, prefix, g, pin(type, 0, 3.81, 270, len, "~", "1") + pin(type, 0, -3.81, 90, len, "~", "2"));
}

// A multi-pin block (op-amp, controlled source): its pins along the bottom, 2 grid apart, pointing
// up into the body; the pins' ends are where their wires start.
double block_pin_x(std::size_t i, std::size_t n) {
  return (static_cast<double>(i) - static_cast<double>(n - 1) / 2.0) * 2 * grid;
}

double block_half_width(std::size_t n) { return block_pin_x(n - 1, n) + grid; }

// A block stands above the first of its nets' rows: its pins' ends a grid above that row, its
// pins 2 grid long, its body 3 grid tall above them, and a grid clear of the row before. So the
// gap before that row is 7 grid where a block stands (row_pitch elsewhere): no row runs along or
// through a block's body, and each pin's wire runs down from its end to its net's row.
constexpr double block_pin_rise = grid, block_pin_length = 2 * grid, block_body_height = 3 * grid;
constexpr double block_row_gap = block_pin_rise + block_pin_length + block_body_height + grid;

std::string block_symbol(const std::string& id, const std::string& prefix, const std::vector<std::string>& names,
                         bool triangle) {
  const std::size_t n = names.size();
  const double half = block_half_width(n);
  std::string g = triangle ? polyline({{-half, 0}, {half, 0}, {0, block_body_height}, {-half, 0}}, "background")
                           : rect(-half, 0, half, block_body_height, "background");
  std::string pins;
  for (std::size_t i = 0; i < n; ++i)
    pins += pin("passive", block_pin_x(i, n), -block_pin_length, 90, block_pin_length, names[i], std::to_string(i + 1));
  return lib_symbol(id, prefix, g, pins, true);
}

// How far a column's symbol reaches either side of its x (the pins and their wires are inside it).
double body_half_width(const SchematicPart& p) {
  return p.nodes.size() == 2 ? two_pin_half_width(p.kind) : block_half_width(p.nodes.size());
}

// The Value a component shows: the layout's, or a block's kind.
std::string shown_value(const SchematicPart& p) {
  return p.nodes.size() != 2 && p.value.empty() ? std::string(to_string(p.kind)) : p.value;
}

// Where a column's Reference and Value start, right of its x: field_dx, or for a block past its
// body's right end.
double field_start(const SchematicPart& p) {
  return p.nodes.size() == 2 ? field_dx : block_half_width(p.nodes.size()) + pitch_step;
}

// How far right of its x a column's Reference and Value reach as KiCad draws them.
double fields_reach(const SchematicPart& p, const std::string& reference) {
  return field_start(p) + std::max(kicad_text_width(reference, text_size), kicad_text_width(shown_value(p), text_size));
}

// The step from a column whose drawing reaches `reach` right of its x to one whose symbol reaches
// `half` left of its x: the text clear of the symbol by text_clearance, on the 50-mil grid.
double column_step(double reach, double half) {
  const double need = reach + text_clearance + half;
  return std::max(min_column_pitch, std::ceil(need / pitch_step - 1e-9) * pitch_step);
}

}  // namespace

std::string kicad_schematic(const ExportRequest& r) {
  const Design& d = r.design();
  const SchematicLayout l = schematic_layout(d);
  Uuids uuid(d.name + "/" + d.part.model);
  // net -> y (mm): row_pitch apart, block_row_gap before the first row of a block's nets.
  std::map<std::string, double> row;
  {
    std::map<std::string, std::size_t> index;
    for (std::size_t i = 0; i < l.nets.size(); ++i) index[l.nets[i].node] = i;
    std::vector<double> gap(l.nets.size(), row_pitch);
    for (const SchematicPart& p : l.parts)
      if (p.nodes.size() != 2) {
        std::size_t first = l.nets.size();
        for (const std::string& n : p.nodes) first = std::min(first, index.at(n));
        gap[first] = block_row_gap;
      }
    double y = y0 - row_pitch;
    for (std::size_t i = 0; i < l.nets.size(); ++i) row[l.nets[i].node] = y += gap[i];
  }
  const double last_row = l.nets.empty() ? y0 : row.at(l.nets.back().node);
  std::map<std::string, std::set<double>> attach;  // net -> the x of every wire end on its row
  // A row (by its y in 1e-4 mm) -> the x spans of the blocks whose pins' wires cross it.
  std::map<long long, std::vector<std::pair<double, double>>> covered;
  auto row_key = [](double y) { return std::llround(y * 1e4); };
  std::string wires, symbols, instances, libs, gyro_note;
  auto wire = [&](double xa, double ya, double xb, double yb) {
    if (xa == xb && ya == yb) return;
    wires += fmt::format("  (wire (pts (xy {} {}) (xy {} {}))\n    {}\n    (uuid {})\n  )\n", mm(xa), mm(ya), mm(xb),
                         mm(yb), stroke(), uuid.next());
  };
  // A field's justification turns with its symbol (KiCad 6's SCH_FIELD::GetBoundingBox): on a
  // symbol turned 180 degrees, "right" is what runs to the right of the field's point.
  auto property = [&](const char* name, const std::string& value, int id, double x, double y, bool hide,
                      int angle = 0) {
    return fmt::format("    (property {} {} (id {}) (at {} {} 0)\n      {}\n    )\n", q(name), q(value), id, mm(x), mm(y),
                       font(hide, angle == 180 ? "right" : "left"));
  };
  const std::vector<SheetModel> models = spice_sheet_models(r.chain);
  const std::string lib_file = spice_lib_file_name(d);
  // KiCad 6's Spice fields (eeschema's netlist_exporter_pspice.cpp): the primitive letter, the
  // model (a value, or a subcircuit of the spice-subckt library), the pins in the model's order.
  auto spice_fields = [&](const std::string& primitive, const std::string& model, const std::string& sequence) {
    std::vector<std::pair<std::string, std::string>> f = {{"Spice_Primitive", primitive}, {"Spice_Model", model},
                                                           {"Spice_Netlist_Enabled", "Y"}, {"Spice_Node_Sequence", sequence}};
    if (primitive == "X") f.push_back({"Spice_Lib_File", lib_file});
    return f;
  };
  std::map<std::string, double> values;       // designator -> SI value, for the Spice_Model fields
  std::map<std::string, std::string> footprint;  // designator -> KiCad footprint ("" = none in its library)
  const std::string size = passive_size(r);
  for (const BomLine& b : bill_of_materials(d)) {
    values[b.ref] = b.value;
    footprint[b.ref] = footprint_of(b, d, size).kicad;
  }
  // KiCad's references: a designator that does not end in a digit (COUT, RAA) is unannotated to
  // KiCad (SCH_REFERENCE::Split), whose netlist and BOM would first renumber it; it gets the
  // lowest number that keeps it unique (COUT1). The design's designator stays in a field.
  std::map<std::string, std::string> reference;
  {
    std::vector<std::string> designators = {l.gyro.ref};
    for (const SchematicPart& p : l.parts) designators.push_back(p.ref);
    std::set<std::string> used(designators.begin(), designators.end());
    for (const std::string& name : designators) {
      std::string k = name;
      for (int n = 1; k.empty() || !std::isdigit(static_cast<unsigned char>(k.back())); ++n)
        if (!used.count(name + std::to_string(n))) k = name + std::to_string(n);
      used.insert(k);
      reference[name] = k;
    }
  }
  // A symbol at (x, y); its Reference and Value from (fx, fy), one above the other (by default
  // right of its x: field_dx).
  auto place = [&](const std::string& lib_id, const SchematicPart& p, const std::string& value, double x, double y,
                   int angle, const std::vector<std::string>& numbers,
                   const std::vector<std::pair<std::string, std::string>>& spice, double fx = -1.0, double fy = -1.0) {
    if (fx < 0) {
      fx = x + field_dx;
      fy = y;
    }
    const std::string id = uuid.next(), fp = footprint[p.ref];
    symbols += fmt::format("  (symbol (lib_id {}) (at {} {} {}) (unit 1)\n    (in_bom yes) (on_board yes)\n    (uuid {})\n",
                           q(lib_id), mm(x), mm(y), angle, id);
    const std::string& ref = reference.at(p.ref);
    symbols += property("Reference", ref, 0, fx, fy - 1.27, false, angle);
    symbols += property("Value", value, 1, fx, fy + 1.27, false, angle);
    symbols += property("Footprint", fp, 2, x, y, true);
    symbols += property("Datasheet", "", 3, x, y, true);
    symbols += property("Designator", p.ref, 4, x, y, true);  // the design's, as the BOM gives it
    int n = 5;
    for (const auto& [k, v] : spice) symbols += property(k.c_str(), v, n++, x, y, true);
    for (const std::string& num : numbers) symbols += fmt::format("    (pin {} (uuid {}))\n", q(num), uuid.next());
    symbols += "  )\n";
    instances += fmt::format("    (path \"/{}\"\n      (reference {}) (unit 1) (value {}) (footprint {})\n    )\n", id,
                             q(ref), q(value), q(fp));
  };

  // The gyro: its pins from the part's pin table, those on a chain node on the right at their
  // net's row (several balls of one net stacked on one point), the rest on the left.
  {
    std::vector<PackagePin> table;
    if (d.part.pin_table) {
      table = d.part.pin_table->pins;
    } else {  // a part file without "pins": the layout's pins, numbered by name
      for (std::size_t i = 0; i < l.gyro.pins.size(); ++i)
        table.push_back({l.gyro.pins[i], l.gyro.pins[i], "", l.gyro.nodes[i], "", ""});
    }
    // RNULL to the supply: the supply pins (AVCC) are on the chain's vs net.
    if (row.count("vs"))
      for (PackagePin& p : table)
        if (p.node.empty() && p.name == "AVCC") p.node = "vs";
    const double body_right = -2 * grid;  // lib coordinates: the pins' ends at x = 0
    double left_y = 0.0, bottom = y0 - last_row;
    std::string pins;
    std::vector<std::string> numbers;
    for (const PackagePin& p : table) {
      numbers.push_back(p.number);
      if (!p.node.empty() && row.count(p.node)) {
        pins += pin(p.node == "gnd" ? "power_in" : "passive", 0, y0 - row[p.node], 180, 2 * grid, p.name, p.number);
        attach[p.node].insert(x0);
      } else {
        pins += pin("passive", body_right - 26 * grid, left_y, 0, 2 * grid, p.name, p.number);
        left_y -= grid;
      }
    }
    bottom = std::min(bottom, left_y) - grid;
    const std::string id = "gyrochain:" + d.part.model;
    libs += lib_symbol(id, "U", rect(body_right - 24 * grid, 2 * grid, body_right, bottom, "background"), pins, true);
    SchematicPart u = l.gyro;
    // The part alone as a subcircuit of the spice-subckt library: one pin per port, the first
    // of the pins on that port's net.
    const SheetModel& m = models.front();
    std::string sequence, missing;
    for (const std::string& node : m.nodes) {
      const auto p = std::find_if(table.begin(), table.end(), [&](const PackagePin& t) { return t.node == node; });
      if (p == table.end()) missing += (missing.empty() ? "" : ", ") + node;
      else sequence += (sequence.empty() ? "" : " ") + p->number;
    }
    // The gyro's Reference and Value above its body's left end, clear of the rows its pins start.
    const double fx = x0 + body_right - 24 * grid, fy = y0 - 2 * grid - 2 * grid;
    if (missing.empty())
      place(id, u, d.part.model, x0, y0, 0, numbers, spice_fields("X", m.model, sequence), fx, fy);
    else
      place(id, u, d.part.model, x0, y0, 0, numbers, {{"Spice_Netlist_Enabled", "N"}}, fx, fy);
    // Where the pin table comes from, wrapped under the symbol.
    std::string note = d.part.pin_table ? "U1 pins: " + d.part.pin_table->source
                                        : "U1 pins: the part file has no pin table (designs/README.md, \"Pins\")";
    std::string unconfirmed;  // the balls no sheet at hand prints (the part file's "unconfirmed")
    for (const PackagePin& p : table)
      if (!p.unconfirmed.empty()) unconfirmed += (unconfirmed.empty() ? "" : ", ") + p.number;
    if (!unconfirmed.empty()) note += ". Unconfirmed balls: " + unconfirmed;
    std::string wrapped, line;
    for (std::size_t a = 0; a < note.size();) {
      std::size_t b = note.find(' ', a);
      if (b == std::string::npos) b = note.size();
      const std::string word = note.substr(a, b - a);
      if (!line.empty() && line.size() + 1 + word.size() > 70) {
        wrapped += line + "\n";
        line.clear();
      }
      line += (line.empty() ? "" : " ") + word;
      a = b + 1;
    }
    wrapped += line;
    gyro_note = fmt::format("  (text {} (at {} {} 0)\n    {}\n    (uuid {})\n  )\n", q(wrapped), mm(x0 - 28 * grid),
                            mm(y0 - bottom + 3 * grid), font(false, "left top"), uuid.next());
  }

  // The columns' x: each as near its left neighbour as that one's texts allow (column_step).
  std::vector<double> column_x;
  double reach = 0.0;  // the gyro's pins end at x0, its fields are above its body
  for (const SchematicPart& p : l.parts) {
    column_x.push_back((column_x.empty() ? x0 : column_x.back()) + column_step(reach, body_half_width(p)));
    reach = std::max(body_half_width(p), fields_reach(p, reference.at(p.ref)));
  }
  // The rows' right end, where the output's label is.
  const double right = (column_x.empty() ? x0 : column_x.back()) + column_step(reach, 0.0);

  // The components, one column each.
  std::set<std::string> drawn;
  for (std::size_t i = 0; i < l.parts.size(); ++i) {
    const SchematicPart& p = l.parts[i];
    const double x = column_x[i];
    if (p.nodes.size() == 2) {
      const std::string kind = p.kind == SchematicKind::resistor    ? "R"
                               : p.kind == SchematicKind::capacitor ? "C"
                               : p.kind == SchematicKind::voltage_source ? "V"
                                                                         : "I";
      const std::string lib_id = "gyrochain:" + kind;
      if (drawn.insert(lib_id).second) libs += two_pin_symbol(lib_id, kind, p.kind);
      const double ya = row.at(p.nodes[0]), yb = row.at(p.nodes[1]);
      // The body between two neighbouring rows of its span, the pair nearest its middle (the
      // middle itself is on a row when an odd number of rows lie between its nets'), so no row
      // runs through it; its wires cross the rows between.
      double ym = ya + row_pitch / 2;  // a part on one net: in the gap below it
      if (ya != yb) {
        const double lo = std::min(ya, yb), hi = std::max(ya, yb), mid = (ya + yb) / 2;
        std::set<double> span;
        for (const auto& [node, y] : row)
          if (y >= lo && y <= hi) span.insert(y);
        ym = (lo + *std::next(span.begin())) / 2;
        for (auto it = span.begin(); std::next(it) != span.end(); ++it) {
          const double m = (*it + *std::next(it)) / 2;
          if (std::abs(m - mid) < std::abs(ym - mid) - 1e-9) ym = m;
        }
      }
      const bool flip = ya > yb;  // pin 1 is drawn on top; turn the part when its first node is below
      const double y1 = flip ? ym + 3.81 : ym - 3.81, y2 = flip ? ym - 3.81 : ym + 3.81;
      wire(x, y1, x, ya);
      wire(x, y2, x, yb);
      attach[p.nodes[0]].insert(x);
      attach[p.nodes[1]].insert(x);
      // A source the rate drives is the spice-subckt library's subcircuit of it, the rate inside.
      const auto m = std::find_if(models.begin(), models.end(), [&](const SheetModel& sm) { return sm.ref == p.ref; });
      if (m != models.end())
        place(lib_id, p, p.value, x, ym, flip ? 180 : 0, {"1", "2"}, spice_fields("X", m->model, "1 2"));
      else
        place(lib_id, p, p.value, x, ym, flip ? 180 : 0, {"1", "2"},
              spice_fields(kind, (kind == "V" || kind == "I" ? "DC " : "") + format_shortest(values[p.ref]), "1 2"));
    } else {
      const bool opamp = p.kind == SchematicKind::opamp;
      const std::string lib_id = opamp ? "gyrochain:OPAMP" : "gyrochain:VCVS";
      if (drawn.insert(lib_id).second) libs += block_symbol(lib_id, opamp ? "U" : "E", p.pins, opamp);
      double lo = 1e300, hi = -1e300;
      for (const std::string& n : p.nodes) {
        lo = std::min(lo, row.at(n));
        hi = std::max(hi, row.at(n));
      }
      // Above its first row (block_row_gap): the pins' ends a grid above it, the body above them.
      const double pin_y = lo - block_pin_rise, sy = pin_y - block_pin_length;
      const double half = block_half_width(p.nodes.size());
      // Its pins' wires run down across the rows from its first to its last: no name there.
      for (const auto& [node, y] : row)
        if (y >= lo && y <= hi) covered[row_key(y)].push_back({x - half, x + half});
      std::vector<std::string> numbers;
      for (std::size_t j = 0; j < p.nodes.size(); ++j) {
        const double px = x + block_pin_x(j, p.nodes.size());
        wire(px, pin_y, px, row.at(p.nodes[j]));
        attach[p.nodes[j]].insert(px);
        numbers.push_back(std::to_string(j + 1));
      }
      const auto m = std::find_if(models.begin(), models.end(), [&](const SheetModel& sm) { return sm.ref == p.ref; });
      std::string sequence;
      for (const std::string& n : numbers) sequence += (sequence.empty() ? "" : " ") + n;
      if (m != models.end())
        place(lib_id, p, shown_value(p), x, sy, 0, numbers, spice_fields("X", m->model, sequence), x + field_start(p), sy);
      else
        place(lib_id, p, shown_value(p), x, sy, 0, numbers, {{"Spice_Netlist_Enabled", "N"}}, x + field_start(p), sy);
    }
  }

  // The rows: one wire between each pair of neighbouring wire ends, the net's name on it, and the
  // output's destination written after that. The output's name is at its row's right end, past
  // every column; another net's name is one grid step into the rightmost stretch of its row between
  // two attachments that holds its text clear of the symbol at the stretch's right end (a block's
  // body reaches a grid left of its pin) and past any block whose pins' wires cross the row, else
  // at the row's end. The row is split at the name, so it too is at a wire's end; no junction is drawn there.
  std::string labels;
  for (const SchematicNet& n : l.nets) {
    std::set<double>& xs = attach[n.node];
    const double y = row.at(n.node);
    if (n.node == l.output_node) xs.insert(right);
    if (xs.size() == 1) xs.insert(*xs.begin() + 2 * grid);
    double at = *xs.rbegin();
    if (n.node != l.output_node) {
      const double outline = n.node == "gnd" ? 2 * (global_label_box * text_size + kicad_text_pen_mm) : 0.0;
      const double w = kicad_text_width(n.node, text_size) + outline;
      for (auto it = xs.rbegin(); std::next(it) != xs.rend(); ++it) {
        double start = *std::next(it) + pitch_step;  // past a block's pins crossing the row
        for (const auto& [c0, c1] : covered[row_key(y)])
          if (start < c1 + text_clearance && start + w > c0 - text_clearance)
            start = std::ceil((c1 + text_clearance - x0) / pitch_step - 1e-9) * pitch_step + x0;
        if (start + w + text_clearance + grid <= *it) {
          at = start;
          break;
        }
      }
    }
    std::set<double> ends = xs;
    ends.insert(at);
    for (auto it = ends.begin(); std::next(it) != ends.end(); ++it) wire(*it, y, *std::next(it), y);
    // Ground is a global label: KiCad names its net "gnd" (a local label's net is "/gnd"), which
    // ngspice reads as node 0.
    if (n.node == "gnd")
      labels += fmt::format("  (global_label {} (shape passive) (at {} {} 0)\n    {}\n    (uuid {})\n  )\n", q(n.node),
                            mm(at), mm(y), font(false, "left"), uuid.next());
    else
      labels += fmt::format("  (label {} (at {} {} 0)\n    {}\n    (uuid {})\n  )\n", q(n.node), mm(at), mm(y),
                            font(false, "left bottom"), uuid.next());
    if (n.node == l.output_node)
      labels += fmt::format("  (text {} (at {} {} 0)\n    {}\n    (uuid {})\n  )\n",
                            q(l.adc ? "to the ADC input" : "OUT: the chain's output"), mm(*xs.rbegin() + 10 * grid),
                            mm(y), font(false, "left bottom"), uuid.next());
  }
  // Junctions where three or more wire ends meet (the rows' inner attachments).
  std::string junctions;
  for (const SchematicNet& n : l.nets) {
    const std::set<double>& xs = attach[n.node];
    for (auto it = std::next(xs.begin()); it != xs.end() && std::next(it) != xs.end(); ++it)
      junctions += fmt::format("  (junction (at {} {}) (diameter 0) (color 0 0 0 0))\n", mm(*it), mm(row.at(n.node)));
  }
  const double width = right + 20 * grid, height = last_row + row_pitch + 40 * grid;
  const char* paper = width <= 297 && height <= 210 ? "A4" : width <= 420 && height <= 297 ? "A3" : "A2";
  std::string s = fmt::format("(kicad_sch (version 20211123) (generator eeschema)\n\n  (uuid {})\n\n  (paper {})\n\n", uuid.next(),
                              q(paper));
  s += fmt::format("  (title_block\n    (title {})\n    (date {})\n    (comment 1 {})\n    (comment 2 {})\n  )\n\n", q(d.name),
                   q(r.date), q("gyrochain export --format kicad-sch " + r.design_file),
                   q("U1 " + d.part.model + (d.part.pin_table ? ", " + d.part.pin_table->package : std::string(": no pin table in its part file"))));
  // The simulation command, so that KiCad's simulator (Inspect > Simulator) runs without its settings
  // dialog: KiCad 6 takes a sheet text that starts with "." as a SPICE directive and the first
  // analysis among them as the command (eeschema's netlist_exporter_pspice_sim.cpp). The sweep is
  // `gyrochain response`'s own default, 0.1 Hz to 10 kHz at 12 points a decade (its 61 points), so
  // the simulator's gain and phase are response's table; U1's subcircuit drives the rate AC 1, so
  // the gain is per deg/s (docs/file-formats.md, "kicad-sch"; tests/check_kicad_sim.py).
  // Its uuid is drawn last, so the other items keep theirs.
  const std::string directive = fmt::format("  (text {} (at {} {} 0)\n    {}\n    (uuid {})\n  )\n", q(".ac dec 12 0.1 10k"),
                        mm(column_x.empty() ? right : column_x.front()), mm(last_row + 3 * grid),
                        font(false, "left bottom"), uuid.next());
  s += "  (lib_symbols\n" + libs + "  )\n\n" + junctions + wires + labels + gyro_note + directive + symbols;
  s += "  (sheet_instances\n    (path \"/\" (page \"1\"))\n  )\n\n  (symbol_instances\n" + instances + "  )\n)\n";
  return s;
}

ExportFormat kicad_sch_format() {
  return {"kicad-sch",
          "the schematic for KiCad 6 (.kicad_sch): the gyro with its data-sheet pins, every component with reference, "
          "value and footprint field, nets by name, the simulator's .ac command",
          ".kicad_sch", {package_parameter()}, [](const ExportRequest& r) { return kicad_schematic(r); }};
}

}  // namespace gyrochain::detail
