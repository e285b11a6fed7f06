// The part's core circuit as data (designs/README.md, "Topology"): the reader of a part file's
// "core" and "internal", and the shipped default cores a part file that declares none gets
// (designs/parts/cores/, compiled in): one for a part with the CMID pin (the ADXRS150 chain of
// docs/theory.md section 1) and one for a part without it (the internal pole's model, Eq. 1.12).
#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <string>

#include "gyrochain/design_limits.hpp"
#include "part_reader.hpp"

namespace gyrochain {

const char* to_string(CoreValue value) {
  switch (value) {
    case CoreValue::own: return "own";
    case CoreValue::half_rout: return "half_rout";
    case CoreValue::supply_v: return "supply_v";
    case CoreValue::vref_v: return "vref_v";
    case CoreValue::demodulator: return "demodulator";
    case CoreValue::cmid: return "cmid";
    case CoreValue::cout: return "cout";
    case CoreValue::rext: return "rext";
    case CoreValue::rnull: return "rnull";
  }
  return "own";
}

const char* to_string(CoreRole role) {
  switch (role) {
    case CoreRole::supply: return "supply";
    case CoreRole::internal: return "internal";
    case CoreRole::support: return "support";
  }
  return "internal";
}

const CoreElement* Part::find_core(const std::string& name) const {
  for (const CoreElement& e : core)
    if (e.name == name) return &e;
  return nullptr;
}

const CoreElement* Part::external_mid_capacitor() const {
  for (const CoreElement& e : core)
    if (e.value_from == CoreValue::cmid) return e.role == CoreRole::support ? &e : nullptr;
  return nullptr;
}

const Component& Part::internal(const std::string& name) const {
  const CoreElement* e = find_core(name);
  if (e == nullptr || (e->value_from != CoreValue::own && e->value_from != CoreValue::half_rout))
    throw InputError(Location{.field = "part"}, "the part " + model + " has no internal " + name +
                                                    " in its core: the datasheet formulas (docs/theory.md "
                                                    "section 1) need it");
  return e->component;
}

Component& Part::internal(const std::string& name) {
  return const_cast<Component&>(static_cast<const Part&>(*this).internal(name));
}

namespace detail {

const char* core_kind_word(StageKind k) {
  switch (k) {
    case StageKind::resistor: return "resistor";
    case StageKind::capacitor: return "capacitor";
    case StageKind::vsource: return "vsource";
    case StageKind::opamp: return "opamp";
    default: return "resistor";
  }
}

namespace {

// The shipped default cores, designs/parts/cores/cmid_pin.json and internal_pole.json in the
// schema of a part file's "core", compiled in by CMakeLists.txt. The table's order is the
// netlist's and the Monte Carlo's (Eq. 7.12): changing it moves every seeded figure.
#include "default_cores.inc"

// The words a row's "value" may be instead of a number, and the element kind each goes on.
struct Binding {
  const char* word;
  CoreValue value;
  bool from_internal;
  StageKind kind;
};
constexpr Binding bindings[] = {
    {"internal", CoreValue::own, true, StageKind::resistor},
    {"half_rout", CoreValue::half_rout, false, StageKind::resistor},
    {"supply_v", CoreValue::supply_v, false, StageKind::vsource},
    {"vref_v", CoreValue::vref_v, false, StageKind::vsource},
    {"demodulator", CoreValue::demodulator, false, StageKind::vsource},
    {"cmid", CoreValue::cmid, false, StageKind::capacitor},
    {"cout", CoreValue::cout, false, StageKind::capacitor},
    {"rext", CoreValue::rext, false, StageKind::resistor},
    {"rnull", CoreValue::rnull, false, StageKind::resistor},
};


std::string lower_word(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

CoreElement read_core_row(const JsonReader& er) {
  er.allow_only({"name", "type", "nodes", "value", "tolerance_percent", "source", "role", "set"});
  CoreElement e;
  e.name = er.string("name");
  if (!valid_name(e.name))
    er.fail("name", "invalid element name \"" + e.name + "\" (letters, digits and _, starting with a letter)");
  const std::string type = er.string("type");
  if (type == "resistor") e.kind = StageKind::resistor;
  else if (type == "capacitor") e.kind = StageKind::capacitor;
  else if (type == "vsource") e.kind = StageKind::vsource;
  else if (type == "opamp") e.kind = StageKind::opamp;
  else er.fail("type", "must be resistor, capacitor, vsource or opamp (a core element), got \"" + type + "\"");
  e.nodes = read_nodes(er, "nodes", e.kind == StageKind::opamp ? 3 : 2);
  if (e.kind != StageKind::opamp && e.nodes[0] == e.nodes[1])
    er.fail("nodes", "both ends on node \"" + e.nodes[0] + "\"");
  const std::string role = er.string_or("role", "internal");
  if (role == "supply") e.role = CoreRole::supply;
  else if (role == "internal") e.role = CoreRole::internal;
  else if (role == "support") e.role = CoreRole::support;
  else er.fail("role", "must be supply, internal or support, got \"" + role + "\"");
  e.set_name = er.string_or("set", "");
  if (e.kind == StageKind::opamp) {
    if (er.has("value") || er.has("tolerance_percent"))
      er.fail(er.has("value") ? "value" : "tolerance_percent", "a core op-amp is ideal: it takes no value");
    e.component.source = er.string_or("source", "");
    return e;
  }
  if (!er.has("value")) er.fail("value", "missing: a number, \"internal\" or the support component it is");
  const nlohmann::json& v = er.json().at("value");
  if (v.is_string()) {
    for (const Binding& b : bindings) {
      if (v.get<std::string>() != b.word) continue;
      if (e.kind != b.kind && !(b.from_internal && e.kind == StageKind::capacitor))
        er.fail("value", std::string("\"") + b.word + "\" goes on a " + core_kind_word(b.kind) + ", not a " + type);
      if (er.has("tolerance_percent") || er.has("source"))
        er.fail(er.has("source") ? "source" : "tolerance_percent",
                std::string("comes with the value: \"") + b.word + "\" gives it");
      e.value_from = b.value;
      e.from_internal = b.from_internal;
      return e;
    }
  }
  if (v.is_string() && !v.get<std::string>().empty() && std::isalpha(static_cast<unsigned char>(v.get<std::string>()[0])))
    er.fail("value", "\"" + v.get<std::string>() + "\" is not a number or one of internal, half_rout, supply_v, "
                     "vref_v, demodulator, cmid, cout, rext, rnull");
  const Unit unit = e.kind == StageKind::resistor ? Unit::ohm : e.kind == StageKind::capacitor ? Unit::farad : Unit::volt;
  e.component.value = e.kind == StageKind::vsource ? er.number("value", unit, Range::closed(-1000.0, 1000.0))
                                                   : er.number("value", unit, value_range(unit, unit == Unit::ohm ? max_component_ohm : max_component_farad));
  e.component.tolerance = er.number_or("tolerance_percent", Unit::percent, 0.0, Range{0, 100, false, true}) / 100.0;
  e.component.source = er.string_or("source", "");
  return e;
}

// One core, read and checked: unique names, each of the part's figures and the design's support
// components exactly once, the pins' nodes present.
void read_core_object(const JsonReader& c, Part& p) {
  c.allow_only({"source", "closed_form", "rail_nodes", "elements"});
  p.core_source = c.string("source");
  p.core_rail_nodes = c.has("rail_nodes") ? read_nodes(c, "rail_nodes", 1) : std::vector<std::string>{};
  for (const std::string& n : p.core_rail_nodes)
    if (n == "gnd" || n == "vs" || n == "vref")
      c.fail("rail_nodes", "\"" + n + "\" is a rail itself: name the node that stands for RNULL's rail (gnd or vs, "
                           "as the design's rnull.to says), e.g. \"rnull_to\"");
  p.core_closed_form = c.boolean_or("closed_form", false);
  const nlohmann::json& arr = c.array("elements");
  std::set<std::string> names;
  std::map<CoreValue, int> count;
  std::set<std::string> nodes;
  p.core.clear();
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const JsonReader er(arr[i], c.origin(), c.pointer("elements") + "/" + std::to_string(i));
    CoreElement e = read_core_row(er);
    e.where = Location{.file = c.origin(), .pointer = c.pointer("elements") + "/" + std::to_string(i)};
    if (!names.insert(upper(e.name)).second)
      er.fail("name", "element name \"" + e.name + "\" is already used (names are case-insensitive)");
    if (e.value_from != CoreValue::own) ++count[e.value_from];
    const auto rail = std::find_first_of(e.nodes.begin(), e.nodes.end(), p.core_rail_nodes.begin(), p.core_rail_nodes.end());
    const bool on_rail = rail != e.nodes.end();
    if (on_rail != (e.value_from == CoreValue::rnull))
      er.fail("nodes", on_rail ? "\"" + *rail + "\" is RNULL's rail: only the \"rnull\" row goes on it"
                               : "the \"rnull\" row goes from a node to its rail, a node the core's \"rail_nodes\" names");
    if (e.value_from == CoreValue::cmid && (e.role == CoreRole::support) != p.has_pin("CMID"))
      er.fail("role", p.has_pin("CMID") ? "the part has the CMID pin: its \"cmid\" row is a support component "
                                          "(\"role\": \"support\")"
                                        : "the part has no CMID pin (\"cmid_pin\": false): its \"cmid\" row is "
                                          "the model's own capacitor, not a support component");
    nodes.insert(e.nodes.begin(), e.nodes.end());
    p.core.push_back(std::move(e));
  }
  for (const Binding& b : bindings) {
    if (b.from_internal || b.value == CoreValue::half_rout) continue;
    if (count[b.value] != 1)
      c.fail("elements", std::string("needs exactly one row with \"value\": \"") + b.word + "\", got " +
                             std::to_string(count[b.value]));
  }
  // The demodulator's trim (Eq. 1.1) and the datasheet figures read RSEN1, RSEN2 and ROUT.
  for (const char* n : {"RSEN1", "RSEN2", "ROUT"}) {
    const CoreElement* e = p.find_core(n);
    if (e == nullptr || e->kind != StageKind::resistor || e->value_from == CoreValue::demodulator ||
        (e->value_from != CoreValue::own && e->value_from != CoreValue::half_rout))
      c.fail("elements", std::string("needs the part's own resistor ") + n +
                             " (its value a number, \"internal\" or \"half_rout\"): the demodulator's trim "
                             "(docs/theory.md Eq. 1.1) reads RSEN1, RSEN2 and ROUT");
  }
  for (const PartPin& pin : p.pins)
    if (!nodes.count(pin.node))
      c.fail("elements", "no element is on node \"" + pin.node + "\", the " + pin.name + " pin's");
}

}  // namespace

void read_core(const JsonReader& r, Part& p, bool cmid_pin) {
  p.core_declared = r.has("core");
  if (p.core_declared) {
    read_core_object(r.object("core"), p);
  } else {
    static const nlohmann::json with_cmid = nlohmann::json::parse(default_core_cmid_pin),
                                without_cmid = nlohmann::json::parse(default_core_internal_pole);
    read_core_object(JsonReader(cmid_pin ? with_cmid : without_cmid,
                                cmid_pin ? "designs/parts/cores/cmid_pin.json" : "designs/parts/cores/internal_pole.json", ""),
                     p);
  }
  // "internal": the value of each row that says "internal", by its lower-case name.
  std::vector<std::string> keys;
  for (const CoreElement& e : p.core)
    if (e.from_internal) keys.push_back(lower_word(e.name));
  if (!keys.empty() || r.has("internal")) {
    const JsonReader in = r.object("internal");
    if (!cmid_pin && (in.has("rsen1") || in.has("rsen2")) &&
        std::find(keys.begin(), keys.end(), in.has("rsen1") ? "rsen1" : "rsen2") == keys.end())
      in.fail(in.has("rsen1") ? "rsen1" : "rsen2",
              "a part without CMID (\"cmid_pin\": false) has no RSEN: the internal pole is modelled "
              "from bandwidth_limit_hz");
    for (auto it = in.json().begin(); it != in.json().end(); ++it)
      if (std::find(keys.begin(), keys.end(), it.key()) == keys.end()) {
        std::string list;
        for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
        in.fail(it.key(), "unknown key (allowed here: " + list + ")");
      }
    for (CoreElement& e : p.core)
      if (e.from_internal)
        e.component = read_component(in.object(lower_word(e.name)), e.kind == StageKind::capacitor ? Unit::farad : Unit::ohm,
                                     e.kind == StageKind::capacitor ? max_component_farad : max_component_ohm, 0.0, true);
  }
  // The model's internal pole (Eq. 1.12): RSEN1 = RSEN2 = ROUT/2, so the demodulator source
  // carries -S0 per deg/s; the capacitor (Design::cmid) puts the pole at bandwidth_limit_hz.
  for (CoreElement& e : p.core) {
    if (e.value_from != CoreValue::half_rout) continue;
    const CoreElement* rout = p.find_core("ROUT");
    if (rout == nullptr || rout->value_from != CoreValue::own)
      r.fail("core", "\"half_rout\" needs a ROUT row with a value of its own");
    e.component = Component{rout->component.value / 2.0, 0.0,
                            "model of the internal demodulator low-pass (no pin), docs/theory.md Eq. 1.12"};
  }
}

}  // namespace detail

}  // namespace gyrochain
