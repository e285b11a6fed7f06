// The schematic's ladder layout and its SVG drawing: nets are rows, components are columns, so
// every connection is a vertical wire from a component's pin to its net's row and nothing needs
// routing (the same layout serves every drawing of the chain).
#include "gyrochain/schematic.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "gyrochain/bom.hpp"
#include "gyrochain/units.hpp"
#include "text_extent.hpp"

namespace gyrochain {

namespace {

constexpr double row_step = 70.0, top = 50.0, column_step = 110.0, first_column = 250.0;

using detail::TextAnchor;
using detail::TextBox;
using detail::TextWeight;

// The clear space the layout keeps between a text's box and the next text or symbol (px). The
// boxes are the glyphs' ink as well as their advance (text_extent.hpp): the last glyph of a text can
// reach up to a px past its advance, which a layout by advances would let touch its neighbour.
constexpr double text_gap = 1.0;

// The labels' sizes (px): a component's designator (bold) and value, a block's pin names, a net's
// name, the gyro's designator (bold), part name, pin names and balls, the output's mark (bold).
constexpr double ref_size = 12.0, value_size = 11.0, pin_size = 9.0, net_size = 10.0, gyro_ref_size = 13.0,
                 gyro_name_size = 12.0, gyro_pin_size = 10.0, balls_size = 8.0, output_size = 12.0;

TextBox box(const std::string& text, double size, TextWeight w, double x, double y, TextAnchor a = TextAnchor::start) {
  return detail::text_box(text, size, w, a, x, y);
}

// The baseline of a text set under another whose box is `above`: its ascender text_gap below.
double baseline_under(const TextBox& above, double size, TextWeight w) {
  return above.y1 + text_gap - box("", size, w, 0.0, 0.0).y0;
}

// Where a component's designator and value start: right of its symbol.
double label_x(const SchematicPart& p) { return p.x + (p.nodes.size() == 2 ? 9.0 : 17.0 + 3.0); }

// How far a component's symbol reaches left of its column (px): a block's half width, a source's
// circle, a capacitor's plates, a resistor's body.
double left_reach(const SchematicPart& p) {
  if (p.nodes.size() != 2) return 17.0;
  switch (p.kind) {
    case SchematicKind::capacitor: return 14.0;
    case SchematicKind::resistor: return 6.0;
    default: return 16.0;
  }
}

// The right end of a component's labels' boxes (the designator, the value and a block's pin
// names), with its column at p.x.
double labels_right(const SchematicPart& p) {
  const double lx = label_x(p);
  double right = std::max(box(p.ref, ref_size, TextWeight::bold, lx, 0.0).x1, box(p.value, value_size, TextWeight::normal, lx, 0.0).x1);
  if (p.nodes.size() != 2)
    for (std::size_t i = 0; i < p.pins.size(); ++i)
      right = std::max(right, box(p.pins[i], pin_size, TextWeight::normal, p.x - 17.0 + 2.0 + 8.0 * static_cast<double>(i), 0.0).x1);
  return right;
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&') o += "&amp;";
    else if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Where pin i of a part meets its net: a two-pin part on its column, a block's pins side by side.
double pin_x(const SchematicPart& p, std::size_t i) {
  return p.nodes.size() == 2 ? p.x : p.x - 17.0 + 6.0 + 8.0 * static_cast<double>(i);
}

}  // namespace

const char* to_string(SchematicKind kind) {
  switch (kind) {
    case SchematicKind::resistor: return "resistor";
    case SchematicKind::capacitor: return "capacitor";
    case SchematicKind::voltage_source: return "voltage source";
    case SchematicKind::current_source: return "current source";
    case SchematicKind::opamp: return "op-amp";
    case SchematicKind::controlled_source: return "controlled source";
    case SchematicKind::gyro: return "gyro";
  }
  return "?";
}

SchematicLayout schematic_layout(const Design& d) {
  SchematicLayout l;
  std::map<std::string, std::string> value;  // designator -> value text, from the BOM
  for (const BomLine& b : bill_of_materials(d)) value[b.ref] = b.value_text;
  l.gyro = {"U1", SchematicKind::gyro, d.part.model, 0.0, {}, {}};
  // The pin of the capacitor the design supplies for f_mid (CMID), when it supplies one (Eq. 1.12).
  const CoreElement* mid = d.part.external_mid_capacitor();
  if (mid)
    for (const PartPin& pin : d.part.pins)
      if (pin.node == mid->nodes[0]) {
        l.gyro.pins.push_back(pin.name);
        l.gyro.nodes.push_back(pin.node);
        break;
      }
  for (const auto& [pin, node] : {std::pair<const char*, const char*>{"SUMJ", "sumj"}, {"RATEOUT", "rateout"}, {"GND", "gnd"}}) {
    l.gyro.pins.push_back(pin);
    l.gyro.nodes.push_back(node);
  }
  for (const std::string& node : l.gyro.nodes) {
    std::string balls;
    if (d.part.pin_table)
      for (const PackagePin& b : d.part.pin_table->pins)
        if (b.node == node) balls += (balls.empty() ? "" : " ") + b.number + (b.unconfirmed.empty() ? "" : "?");
    l.gyro_balls.push_back(balls);
  }
  auto two = [&](const std::string& ref, SchematicKind kind, const std::string& a, const std::string& b) {
    l.parts.push_back({ref, kind, value[ref], 0.0, {"1", "2"}, {lower(a), lower(b)}});
  };
  if (mid) two(mid->name, SchematicKind::capacitor, mid->nodes[0], mid->nodes[1]);
  two("COUT", SchematicKind::capacitor, "sumj", "rateout");
  if (d.rext) two("REXT", SchematicKind::resistor, "rateout", "sumj");
  if (d.rnull) two("RNULL", SchematicKind::resistor, "sumj", d.rnull_to == NullRail::gnd ? "gnd" : "vs");
  for (const StageElement& e : d.stages) {
    switch (e.kind) {
      case StageKind::resistor: two(e.name, SchematicKind::resistor, e.nodes[0], e.nodes[1]); break;
      case StageKind::capacitor: two(e.name, SchematicKind::capacitor, e.nodes[0], e.nodes[1]); break;
      case StageKind::vsource:
      case StageKind::isource:
        two(e.name, e.kind == StageKind::vsource ? SchematicKind::voltage_source : SchematicKind::current_source, e.nodes[0], e.nodes[1]);
        if (e.rate_gain != 0.0)  // driven by the rate: its gain beside the value
          l.parts.back().value += " + " + format_engineering(e.rate_gain, e.kind == StageKind::vsource ? Unit::volt : Unit::ampere) +
                                  "/(°/s)";
        break;
      case StageKind::vcvs:
        l.parts.push_back({e.name, SchematicKind::controlled_source, value[e.name], 0.0, {"+", "-", "c+", "c-"},
                           {lower(e.nodes[0]), lower(e.nodes[1]), lower(e.nodes[2]), lower(e.nodes[3])}});
        break;
      case StageKind::opamp:
        l.parts.push_back({e.name, SchematicKind::opamp, value[e.name], 0.0, {"+", "-", "out"},
                           {lower(e.nodes[0]), lower(e.nodes[1]), lower(e.nodes[2])}});
        break;
    }
  }
  // Rows: the gyro's nets, then each new net in the order the components reach it, ground last.
  std::vector<std::string> order;
  auto add = [&](const std::string& n) {
    if (n != "gnd" && std::find(order.begin(), order.end(), n) == order.end()) order.push_back(n);
  };
  if (d.rnull && d.rnull_to == NullRail::supply) add("vs");
  for (const std::string& n : l.gyro.nodes) add(n);
  for (const SchematicPart& p : l.parts)
    for (const std::string& n : p.nodes) add(n);
  order.push_back("gnd");
  l.gyro_x = 20.0;
  l.gyro_width = 130.0;
  // Columns: column_step apart, or further where a component's labels would reach the next
  // column's symbol (their boxes and text_gap before it).
  double next_x = first_column;
  for (std::size_t i = 0; i < l.parts.size(); ++i) {
    l.parts[i].x = next_x;
    next_x += column_step;
    if (i + 1 < l.parts.size())  // on whole px, as the rest of the drawing
      next_x = std::max(next_x, std::ceil(labels_right(l.parts[i]) + text_gap + left_reach(l.parts[i + 1])));
  }
  const double right = next_x - 40.0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    SchematicNet net{order[i], top + row_step * static_cast<double>(i), 1e300, -1e300};
    auto reach = [&net](double x) {
      net.x_min = std::min(net.x_min, x);
      net.x_max = std::max(net.x_max, x);
    };
    for (const std::string& n : l.gyro.nodes)
      if (n == net.node) reach(l.gyro_x + l.gyro_width);
    for (const SchematicPart& p : l.parts)
      for (std::size_t k = 0; k < p.nodes.size(); ++k)
        if (p.nodes[k] == net.node) reach(pin_x(p, k));
    l.output_node = lower(d.output);
    if (net.node == l.output_node) reach(right);
    if (net.x_min > net.x_max) net.x_min = net.x_max = first_column;  // a net only a source names
    l.nets.push_back(net);
  }
  l.adc = d.simulation.adc.has_value();
  // The output's arrow after its net's name (the name's box, text_gap and the arrow's stroke), its
  // mark after the arrow; the drawing wide enough for the mark's box.
  l.output_x = right + 30.0;
  double ink_right = right;
  for (const SchematicNet& n : l.nets) {
    const TextBox name = box(n.node, net_size, TextWeight::normal, n.x_max + 4.0, n.y + 3.0);
    ink_right = std::max(ink_right, name.x1);
    if (n.node == l.output_node) l.output_x = std::max(l.output_x, std::ceil(name.x1 + text_gap + 0.75));
  }
  ink_right = std::max(ink_right, box(l.adc ? "ADC" : "OUT", output_size, TextWeight::bold, l.output_x + 22.0, 0.0).x1);
  for (const SchematicPart& p : l.parts) ink_right = std::max(ink_right, labels_right(p));
  l.width = std::max(right + 90.0, std::ceil(ink_right + text_gap));
  l.height = top + row_step * static_cast<double>(order.size()) + 10.0;
  return l;
}

namespace {

double row_of(const SchematicLayout& l, const std::string& node) {
  for (const SchematicNet& n : l.nets)
    if (n.node == node) return n.y;
  return 0.0;
}

// A two-pin symbol in its column between two rows, pins from a to b.
std::string two_pin(const SchematicPart& p, double ya, double yb) {
  const double x = p.x, y0 = std::min(ya, yb), y1 = std::max(ya, yb), ym = (y0 + y1) / 2.0;
  std::string s = fmt::format("<g class=\"part\" id=\"{}\">\n", xml_escape(p.ref));
  const double half = p.kind == SchematicKind::capacitor ? 5.0 : 18.0;
  s += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\"/><line x1=\"{0}\" y1=\"{3}\" x2=\"{0}\" y2=\"{4}\"/>\n",
                   x, y0, ym - half, ym + half, y1);
  if (p.kind == SchematicKind::resistor) {
    s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"12\" height=\"36\" fill=\"white\"/>\n", x - 6, ym - 18);
  } else if (p.kind == SchematicKind::capacitor) {
    s += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke-width=\"3\"/>"
                     "<line x1=\"{0}\" y1=\"{3}\" x2=\"{2}\" y2=\"{3}\" stroke-width=\"3\"/>\n",
                     x - 14, ym - 5, x + 14, ym + 5);
  } else {
    s += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"16\" fill=\"white\"/>\n", x, ym);
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"12\">{}</text>\n", x, ym + 4,
                     p.kind == SchematicKind::voltage_source ? "V" : "I");
  }
  s += fmt::format("<circle cx=\"{0}\" cy=\"{1}\" r=\"2.5\" fill=\"black\"/><circle cx=\"{0}\" cy=\"{2}\" r=\"2.5\" fill=\"black\"/>\n",
                   x, ya, yb);
  // The designator, and the value under its box.
  const double lx = label_x(p), ref_y = ym - 4;
  const double value_y = baseline_under(box(p.ref, ref_size, TextWeight::bold, lx, ref_y), value_size, TextWeight::normal);
  s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\" font-weight=\"bold\">{}</text>\n", lx, ref_y, ref_size,
                   xml_escape(p.ref));
  s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\">{}</text>\n", lx, value_y, value_size, xml_escape(p.value));
  return s + "</g>\n";
}

// A multi-pin block (op-amp, controlled source) spanning the rows of its pins.
std::string block(const SchematicPart& p, const SchematicLayout& l) {
  double y0 = 1e300, y1 = -1e300;
  for (const std::string& n : p.nodes) {
    y0 = std::min(y0, row_of(l, n));
    y1 = std::max(y1, row_of(l, n));
  }
  const double x = p.x, w = 34.0, top_y = y0 + 14.0, bottom_y = std::max(y1 - 14.0, top_y + 30.0);
  std::string s = fmt::format("<g class=\"part\" id=\"{}\">\n", xml_escape(p.ref));
  if (p.kind == SchematicKind::opamp)
    s += fmt::format("<polygon points=\"{},{} {},{} {},{}\" fill=\"white\"/>\n", x - w / 2, top_y, x - w / 2, bottom_y,
                     x + w / 2, (top_y + bottom_y) / 2);
  else
    s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"white\"/>\n", x - w / 2, top_y, w,
                     bottom_y - top_y);
  for (std::size_t i = 0; i < p.nodes.size(); ++i) {
    const double y = row_of(l, p.nodes[i]);
    const double yp = std::clamp(y, top_y + 6.0, bottom_y - 6.0);
    const double xp = pin_x(p, i);
    s += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\"/><circle cx=\"{0}\" cy=\"{1}\" r=\"2.5\" fill=\"black\"/>\n",
                     xp, y, yp);
    s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\">{}</text>\n", x - w / 2 + 2 + 8 * static_cast<double>(i),
                     yp + (y < yp ? 10 : -3), pin_size, xml_escape(p.pins[i]));
  }
  const double lx = label_x(p), ref_y = top_y + 10;
  const double value_y = baseline_under(box(p.ref, ref_size, TextWeight::bold, lx, ref_y), value_size, TextWeight::normal);
  s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\" font-weight=\"bold\">{}</text>\n", lx, ref_y, ref_size,
                   xml_escape(p.ref));
  s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\">{}</text>\n", lx, value_y, value_size, xml_escape(p.value));
  return s + "</g>\n";
}

}  // namespace

std::string schematic_svg(const Design& d) {
  const SchematicLayout l = schematic_layout(d);
  std::string s = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"sans-serif\">\n<title>{2}: schematic</title>\n<style>text {{ fill: black; stroke: none; }}</style>\n"
      "<g stroke=\"black\" stroke-width=\"1.5\" fill=\"none\">\n",
      l.width, l.height, xml_escape(d.name));
  // The nets: one row each, with its name at the left end.
  for (const SchematicNet& n : l.nets) {
    s += fmt::format("<line class=\"net\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>\n", n.x_min, n.y, n.x_max, n.y);
    s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\" fill=\"#555\" stroke=\"none\">{}</text>\n", n.x_max + 4,
                     n.y + 3, net_size, xml_escape(n.node));
  }
  // The gyro: a block whose pins run right to their nets. Its reference and part name sit in the
  // gap below the first pin, clear of every pin's name and balls (beside the first pin's name, the
  // part name touched it).
  const double gy0 = l.nets.front().y - 15.0, gy1 = row_of(l, "gnd") + 20.0;
  s += fmt::format("<g class=\"part\" id=\"U1\">\n<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#eef\"/>\n",
                   l.gyro_x, gy0, l.gyro_width - 30.0, gy1 - gy0);
  const double u1_y = l.nets.front().y + 30.0;
  const double name_y = baseline_under(box(l.gyro.ref, gyro_ref_size, TextWeight::bold, l.gyro_x + 8, u1_y), gyro_name_size,
                                       TextWeight::normal);
  s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\" font-weight=\"bold\" fill=\"black\" stroke=\"none\">{}</text>\n",
                   l.gyro_x + 8, u1_y, gyro_ref_size, xml_escape(l.gyro.ref));
  s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\" fill=\"black\" stroke=\"none\">{}</text>\n", l.gyro_x + 8,
                   name_y, gyro_name_size, xml_escape(l.gyro.value));
  for (std::size_t i = 0; i < l.gyro.pins.size(); ++i) {
    const double y = row_of(l, l.gyro.nodes[i]);
    s += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>\n", l.gyro_x + l.gyro_width - 30.0, y,
                     l.gyro_x + l.gyro_width, y);
    const double px = l.gyro_x + l.gyro_width - 33.0;
    s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"end\" fill=\"black\" stroke=\"none\">{}</text>\n",
                     px, y + 3, gyro_pin_size, l.gyro.pins[i]);
    if (!l.gyro_balls[i].empty())  // the balls on that net, under the pin's name
      s += fmt::format("<text class=\"balls\" x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"end\" fill=\"#444\" "
                       "stroke=\"none\">{}</text>\n",
                       px,
                       baseline_under(box(l.gyro.pins[i], gyro_pin_size, TextWeight::normal, px, y + 3, TextAnchor::end),
                                      balls_size, TextWeight::normal),
                       balls_size, xml_escape(l.gyro_balls[i]));
  }
  s += "</g>\n";
  for (const SchematicPart& p : l.parts) {
    s += p.nodes.size() == 2 ? two_pin(p, row_of(l, p.nodes[0]), row_of(l, p.nodes[1])) : block(p, l);
  }
  // The output: an arrow to the ADC (or OUT) at the end of its row.
  for (const SchematicNet& n : l.nets)
    if (n.node == l.output_node) {
      s += fmt::format("<g class=\"output\" id=\"{}\"><polygon points=\"{},{} {},{} {},{}\" fill=\"#fdd\"/>"
                       "<text x=\"{}\" y=\"{}\" font-size=\"{}\" font-weight=\"bold\" fill=\"black\" stroke=\"none\">{}</text></g>\n",
                       l.adc ? "ADC" : "OUT", l.output_x, n.y - 12, l.output_x, n.y + 12, l.output_x + 20, n.y,
                       l.output_x + 22, n.y + 4, output_size, l.adc ? "ADC" : "OUT");
      break;
    }
  s += "</g>\n</svg>\n";
  return s;
}

}  // namespace gyrochain
