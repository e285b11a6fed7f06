// Design-file loader: part data, internal and external components, stages, validation.
#include "gyrochain/design.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "json_reader.hpp"
#include "part_reader.hpp"

#include <cstdlib>

// Where part files are looked up after the design's own directory: the source tree's designs/
// (for a build-tree binary) and the installed data directory.
#ifndef GYROCHAIN_BUILD_DATA_DIR
#define GYROCHAIN_BUILD_DATA_DIR ""
#endif
#ifndef GYROCHAIN_INSTALL_DATA_DIR
#define GYROCHAIN_INSTALL_DATA_DIR ""
#endif

namespace gyrochain {

using detail::JsonReader;
using detail::Range;
using nlohmann::json;

const char* to_string(NullRail rail) { return rail == NullRail::gnd ? "gnd" : "supply"; }

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot be read");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path + ": read error");
  return ss.str();
}

namespace {

constexpr double max_ohm = 1e12;
constexpr double max_farad = 1.0;

Component read_component(const JsonReader& r, Unit unit, double max_value,
                         double default_tolerance, bool require_source) {
  r.allow_only({"value", "tolerance_percent", "source"});
  Component c;
  c.value = r.number("value", unit, Range::positive(max_value));
  c.tolerance = (require_source ? r.number("tolerance_percent", Unit::percent, Range{0.0, 100.0, false, true})
                                : r.number_or("tolerance_percent", Unit::percent,
                                              default_tolerance * 100.0, Range{0.0, 100.0, false, true})) /
                100.0;
  c.source = require_source ? r.string("source") : r.string_or("source", "");
  return c;
}

// An external component: an object {value, tolerance_percent, source} or, as shorthand, just
// its value (number or "22n"), which takes the default tolerance.
Component read_external(const JsonReader& parent, const std::string& key, Unit unit,
                        double max_value, double default_tolerance) {
  if (!parent.has(key)) parent.fail(key, "missing (required, in " + std::string(unit_symbol(unit)) + ")");
  const json& v = parent.json().at(key);
  if (v.is_object()) return read_component(parent.object(key), unit, max_value, default_tolerance, false);
  Component c;
  c.value = JsonReader::to_number(v, parent.origin(), parent.pointer(key), unit, Range::positive(max_value));
  c.tolerance = default_tolerance;
  return c;
}

Part read_part(const JsonReader& r) {
  if (r.has("bias_correlation_s"))
    r.fail("bias_correlation_s",
           "no longer used: the bias instability is now a flicker floor, and its upper end is "
           "bias_floor_tau_max_s (designs/README.md)");
  r.allow_only({"model", "source", "supply_v", "vref_v", "sensitivity_mv_per_dps",
                "sensitivity_tolerance_percent", "null_v", "null_tolerance_v", "output_min_v",
                "output_max_v", "noise_density_dps_per_rthz", "range_dps", "rate_limit_dps",
                "internal", "bias_instability_dps", "bias_floor_tau_max_s",
                "rate_random_walk_dps_per_rt_s", "null_tempco_v_per_k",
                "sensitivity_tempco_percent_per_k", "nonlinearity_percent_fs"});
  Part p;
  p.model = r.string("model");
  p.source = r.string_or("source", "");
  p.supply_v = r.number("supply_v", Unit::volt, Range::positive(100.0));
  p.vref_v = r.number("vref_v", Unit::volt, Range{0.0, p.supply_v, true, true});
  p.sensitivity_v_per_dps =
      r.number("sensitivity_mv_per_dps", Unit::none, Range::positive(1000.0)) * 1e-3;
  p.sensitivity_tolerance =
      r.number_or("sensitivity_tolerance_percent", Unit::percent, 10.0, Range{0.0, 100.0, false, true}) /
      100.0;
  p.null_v = r.number("null_v", Unit::volt, Range::closed(0.0, p.supply_v));
  p.null_tolerance_v = r.number_or("null_tolerance_v", Unit::volt, 0.3, Range::non_negative(p.supply_v));
  p.output_min_v = r.number("output_min_v", Unit::volt, Range{0.0, p.supply_v, false, true});
  p.output_max_v = r.number("output_max_v", Unit::volt, Range{p.output_min_v, p.supply_v, true, false});
  p.noise_density_dps_per_rthz =
      r.number("noise_density_dps_per_rthz", Unit::none, Range::non_negative(100.0));
  p.range_dps = r.number("range_dps", Unit::dps, Range::positive(1e5));
  p.rate_limit_dps = r.number_or("rate_limit_dps", Unit::dps, 4.0 * p.range_dps,
                                 Range{p.range_dps, 1e6, false, false});
  p.bias_instability_dps = r.number_or("bias_instability_dps", Unit::dps, 0.0, Range::non_negative(100.0));
  p.bias_floor_tau_max_s = r.number_or("bias_floor_tau_max_s", Unit::second, 1000.0, Range::positive(1e7));
  p.rate_random_walk_dps_per_rt_s =
      r.number_or("rate_random_walk_dps_per_rt_s", Unit::none, 0.0, Range::non_negative(100.0));
  p.null_tempco_v_per_k = r.number_or("null_tempco_v_per_k", Unit::none, 0.0, Range::closed(-1.0, 1.0));
  p.sensitivity_tempco_percent_per_k =
      r.number_or("sensitivity_tempco_percent_per_k", Unit::none, 0.0, Range::closed(-10.0, 10.0));
  p.nonlinearity_percent_fs =
      r.number_or("nonlinearity_percent_fs", Unit::none, 0.0, Range::closed(-10.0, 10.0));
  const JsonReader in = r.object("internal");
  in.allow_only({"rsen1", "rsen2", "rout"});
  p.rsen1 = read_component(in.object("rsen1"), Unit::ohm, max_ohm, 0.0, true);
  p.rsen2 = read_component(in.object("rsen2"), Unit::ohm, max_ohm, 0.0, true);
  p.rout = read_component(in.object("rout"), Unit::ohm, max_ohm, 0.0, true);
  return p;
}

// The optional "simulation" section: ADC and rate-table reference error (docs/simulation.md).
SimulationSpec read_simulation(const JsonReader& r) {
  r.allow_only({"adc", "table"});
  SimulationSpec s;
  if (r.has("adc")) {
    const JsonReader a = r.object("adc");
    a.allow_only({"bits", "min_v", "max_v", "sample_rate_hz"});
    AdcSpec adc;
    adc.bits = static_cast<int>(a.integer("bits", 1, 32));
    adc.min_v = a.number_or("min_v", Unit::volt, 0.0, Range::closed(-1000.0, 1000.0));
    adc.max_v = a.number("max_v", Unit::volt, Range{adc.min_v, 1000.0, true, false});
    adc.sample_rate_hz = a.number("sample_rate_hz", Unit::hertz, Range::positive(1e9));
    s.adc = adc;
  }
  if (r.has("table")) {
    const JsonReader t = r.object("table");
    t.allow_only({"rate_jitter_dps", "jitter_correlation_s", "photogate_resolution_dps"});
    s.table.rate_jitter_dps = t.number_or("rate_jitter_dps", Unit::dps, 0.0, Range::non_negative(1e4));
    s.table.jitter_correlation_s = t.number_or("jitter_correlation_s", Unit::second, 0.1, Range::positive(1e7));
    s.table.photogate_resolution_dps =
        t.number_or("photogate_resolution_dps", Unit::dps, 0.0, Range::non_negative(1e4));
  }
  return s;
}

bool valid_name(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  if (!std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// Node names are case-insensitive (as in SPICE): kept in lower case.
std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::vector<std::string> read_nodes(const JsonReader& r, const std::string& key, std::size_t count) {
  const json& a = r.array(key);
  if (a.size() != count)
    r.fail(key, "must list " + std::to_string(count) + " node names, got " + std::to_string(a.size()));
  std::vector<std::string> nodes;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string ptr = r.pointer(key) + "/" + std::to_string(i);
    if (!a[i].is_string())
      throw InputError(r.origin() + ": " + ptr + ": node name must be a string, got " +
                       detail::json_type_name(a[i]));
    std::string n = lower(a[i].get<std::string>());
    if (!valid_name(n) && n != "0")
      throw InputError(r.origin() + ": " + ptr + ": invalid node name \"" + n +
                       "\" (letters, digits and _, starting with a letter)");
    if (n == "0") n = "gnd";
    nodes.push_back(n);
  }
  return nodes;
}

std::string node_of(const JsonReader& r, const std::string& key) {
  const std::string n = lower(r.string(key));
  if (n == "0") return "gnd";
  if (!valid_name(n))
    r.fail(key, "invalid node name \"" + n + "\" (letters, digits and _, starting with a letter)");
  return n;
}

StageElement read_stage(const JsonReader& r) {
  StageElement e;
  const std::string type = r.string("type");
  e.name = r.string("name");
  if (!valid_name(e.name))
    r.fail("name", "invalid element name \"" + e.name + "\" (letters, digits and _, starting with a letter)");
  if (type == "resistor" || type == "capacitor" || type == "vsource" || type == "isource") {
    r.allow_only({"type", "name", "nodes", "value", "tolerance_percent", "source"});
    e.nodes = read_nodes(r, "nodes", 2);
    if (type == "resistor") {
      e.kind = StageKind::resistor;
      e.value = r.number("value", Unit::ohm, Range::positive(max_ohm));
      e.tolerance = r.number_or("tolerance_percent", Unit::percent, 1.0, Range{0, 100, false, true}) / 100.0;
    } else if (type == "capacitor") {
      e.kind = StageKind::capacitor;
      e.value = r.number("value", Unit::farad, Range::positive(max_farad));
      e.tolerance = r.number_or("tolerance_percent", Unit::percent, 10.0, Range{0, 100, false, true}) / 100.0;
    } else if (type == "vsource") {
      e.kind = StageKind::vsource;
      e.value = r.number("value", Unit::volt, Range::closed(-1000.0, 1000.0));
      e.tolerance = r.number_or("tolerance_percent", Unit::percent, 0.0, Range{0, 100, false, true}) / 100.0;
    } else {
      e.kind = StageKind::isource;
      e.value = r.number("value", Unit::ampere, Range::closed(-10.0, 10.0));
      e.tolerance = r.number_or("tolerance_percent", Unit::percent, 0.0, Range{0, 100, false, true}) / 100.0;
    }
    if (e.nodes[0] == e.nodes[1]) r.fail("nodes", "both ends on node \"" + e.nodes[0] + "\"");
  } else if (type == "vcvs") {
    r.allow_only({"type", "name", "nodes", "control", "gain", "source"});
    e.kind = StageKind::vcvs;
    e.nodes = read_nodes(r, "nodes", 2);
    const auto ctl = read_nodes(r, "control", 2);
    e.nodes.insert(e.nodes.end(), ctl.begin(), ctl.end());
    e.gain = r.number("gain", Unit::none, Range::closed(-1e12, 1e12));
    if (e.nodes[0] == e.nodes[1]) r.fail("nodes", "both ends on node \"" + e.nodes[0] + "\"");
  } else if (type == "opamp") {
    r.allow_only({"type", "name", "in_p", "in_n", "out", "gain", "gbw_hz", "swing_min_v", "swing_max_v", "source"});
    e.kind = StageKind::opamp;
    e.nodes = {node_of(r, "in_p"), node_of(r, "in_n"), node_of(r, "out")};
    e.gain = r.number_or("gain", Unit::none, 0.0, Range{1.0, 1e12, false, false});
    e.gbw_hz = r.number_or("gbw_hz", Unit::hertz, 0.0, Range::positive(1e12));
    if (e.gbw_hz > 0.0 && e.gain == 0.0)
      r.fail("gbw_hz", "needs \"gain\" (the open-loop DC gain) as well");
    if (e.nodes[2] == "gnd") r.fail("out", "an op-amp output cannot be gnd");
    if (r.has("swing_min_v")) e.swing_min_v = r.number("swing_min_v", Unit::volt, Range::closed(-1000.0, 1000.0));
    if (r.has("swing_max_v")) e.swing_max_v = r.number("swing_max_v", Unit::volt, Range::closed(-1000.0, 1000.0));
    if (e.swing_min_v && e.swing_max_v && !(*e.swing_min_v < *e.swing_max_v))
      r.fail("swing_max_v", "must be above swing_min_v (" + format_shortest(*e.swing_min_v) + " V), got " +
                                format_shortest(*e.swing_max_v) + " V");
  } else {
    r.fail("type", "unknown element type \"" + type +
                       "\" (allowed: resistor, capacitor, vsource, isource, vcvs, opamp)");
  }
  return e;
}

std::filesystem::path find_part(const std::string& name, const std::filesystem::path& design_dir,
                                const std::vector<std::string>& part_dirs) {
  std::vector<std::filesystem::path> dirs;
  dirs.push_back(design_dir / "parts");
  dirs.push_back(design_dir.parent_path() / "parts");
  for (const auto& d : part_dirs) dirs.emplace_back(d);
  if (const char* env = std::getenv("GYROCHAIN_PARTS_DIR"); env != nullptr && *env != '\0')
    dirs.emplace_back(env);
  for (const char* data : {GYROCHAIN_BUILD_DATA_DIR, GYROCHAIN_INSTALL_DATA_DIR})
    if (*data != '\0') dirs.push_back(std::filesystem::path(data) / "parts");
  std::error_code ec;
  for (const auto& d : dirs) {
    auto p = d / (name + ".json");
    if (std::filesystem::is_regular_file(p, ec)) return p;
  }
  return {};
}

}  // namespace

namespace detail {

Part read_part_member(const JsonReader& r, const std::string& key, const std::vector<std::string>& part_dirs) {
  // The part: a name (parts/NAME.json) or an object, optionally {"base": NAME, overrides...}.
  if (!r.has(key)) r.fail(key, "missing (a part name such as \"adxrs150\" or a part object)");
  const std::filesystem::path dir = std::filesystem::path(r.origin()).parent_path();
  const json& pj = r.json().at(key);
  std::string base_name;
  json part_json;
  if (pj.is_string()) {
    base_name = pj.get<std::string>();
  } else if (pj.is_object()) {
    part_json = pj;
    if (pj.contains("base")) {
      if (!pj.at("base").is_string())
        r.fail(key, "\"base\" must be a part name string, got " + json_type_name(pj.at("base")));
      base_name = pj.at("base").get<std::string>();
      part_json.erase("base");
    }
  } else {
    r.fail(key, "must be a part name or an object, got " + json_type_name(pj));
  }
  if (base_name.empty()) return read_part(JsonReader(pj, r.origin(), r.pointer(key)));
  if (!valid_name(base_name)) r.fail(key, "invalid part name \"" + base_name + "\"");
  const auto path = find_part(base_name, dir, part_dirs);
  if (path.empty())
    r.fail(key, "no part file \"" + base_name + ".json\" in " + (dir / "parts").string() +
                    " or the installed parts directory (GYROCHAIN_PARTS_DIR adds one)");
  const std::string ptext = read_text_file(path.string());
  json base = parse_json_text(ptext, path.string());
  // Validate the part file on its own first, so its errors name it.
  (void)read_part(JsonReader(base, path.string(), ""));
  if (!part_json.is_null()) base.merge_patch(part_json);
  return read_part(JsonReader(base, r.origin(), r.pointer(key)));
}

}  // namespace detail

Design parse_design(const std::string& text, const std::string& origin,
                    const std::vector<std::string>& part_dirs) {
  const json root = detail::parse_json_text(text, origin);
  const JsonReader r(root, origin, "");
  r.allow_only({"name", "description", "part", "external", "stages", "output", "simulation"});
  Design d;
  d.file = origin;
  d.name = r.string_or("name", std::filesystem::path(origin).stem().string());
  d.description = r.string_or("description", "");

  d.part = detail::read_part_member(r, "part", part_dirs);

  const JsonReader ex = r.object("external");
  ex.allow_only({"cmid", "cout", "rext", "rnull"});
  d.cmid = read_external(ex, "cmid", Unit::farad, max_farad, 0.10);
  d.cout = read_external(ex, "cout", Unit::farad, max_farad, 0.10);
  if (ex.has("rext")) d.rext = read_external(ex, "rext", Unit::ohm, max_ohm, 0.01);
  if (ex.has("rnull")) {
    const JsonReader rn = ex.object("rnull");
    rn.allow_only({"value", "tolerance_percent", "source", "to"});
    Component c;
    c.value = rn.number("value", Unit::ohm, Range::positive(max_ohm));
    c.tolerance = rn.number_or("tolerance_percent", Unit::percent, 1.0, Range{0, 100, false, true}) / 100.0;
    c.source = rn.string_or("source", "");
    const std::string to = rn.string("to");
    if (to == "gnd")
      d.rnull_to = NullRail::gnd;
    else if (to == "supply")
      d.rnull_to = NullRail::supply;
    else
      rn.fail("to", "must be \"gnd\" or \"supply\", got \"" + to + "\"");
    d.rnull = c;
  }

  std::set<std::string> names = {"RSEN1", "RSEN2", "CMID", "ROUT", "COUT", "REXT",
                                 "RNULL", "VS",    "VREF", "VDEM", "EDEM", "VRATE", "XAMP"};
  if (r.has("stages")) {
    const json& st = r.array("stages");
    for (std::size_t i = 0; i < st.size(); ++i) {
      const JsonReader er(st[i], origin, "/stages/" + std::to_string(i));
      StageElement e = read_stage(er);
      if (!names.insert(upper(e.name)).second)
        er.fail("name", "element name \"" + e.name + "\" is already used (names are case-insensitive)");
      d.stages.push_back(std::move(e));
    }
  }
  d.output = lower(r.string_or("output", "rateout"));
  if (d.output == "0") d.output = "gnd";
  {
    std::set<std::string> nodes = {"vs", "vref", "dem", "mid", "sumj", "rateout"};
    for (const auto& e : d.stages) nodes.insert(e.nodes.begin(), e.nodes.end());
    if (!nodes.count(d.output))
      r.fail("output", "no node named \"" + d.output + "\" in the chain or its stages");
  }
  if (r.has("simulation")) d.simulation = read_simulation(r.object("simulation"));
  return d;
}

Design load_design(const std::string& path, const std::vector<std::string>& part_dirs) {
  return parse_design(read_text_file(path), path, part_dirs);
}

}  // namespace gyrochain
