// Design overrides (`--set NAME=VALUE`): a JSON merge patch on the design file, before validation,
// its element names taken from the design's element table (chain.hpp).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>
#include <system_error>
#include <vector>

#include "gyrochain/chain.hpp"
#include "gyrochain/design.hpp"
#include "gyrochain/override_names.hpp"
#include "gyrochain/error.hpp"
#include "json_reader.hpp"
#include "parse_double.hpp"
#include "part_reader.hpp"
#include "text_file.hpp"

namespace gyrochain {

using nlohmann::json;

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The text of the override, as the user wrote it, for messages.
std::string text_of(const DesignOverride& o) { return o.name + "=" + o.value; }

[[noreturn]] void fail(const DesignOverride& o, const std::string& what) {
  throw InputError("set", text_of(o) + ": " + what);
}

// A VALUE as JSON: "none" is null (the merge patch removes the key), a plain decimal number is a
// number (so integer keys such as adc.bits read), anything else a string the loader parses
// ("27n", "1.2M", "supply").
json value_json(const DesignOverride& o, bool text_only) {
  const std::string& v = o.value;
  if (v == "none") return nullptr;
  if (!text_only) {
    double x = 0.0;
    const auto r = parse_double(v.data(), v.data() + v.size(), x);
    if (r.ec == std::errc() && r.ptr == v.data() + v.size()) {
      // JSON has no NaN or infinity: a merge patch would carry it as null and drop the key.
      if (!std::isfinite(x)) fail(o, "the value must be a finite number");
      if (x == static_cast<double>(static_cast<long long>(x)) && v.find_first_of(".eE") == std::string::npos)
        return static_cast<long long>(x);
      return x;
    }
  }
  return v;
}

// Which key of a component a suffix names; "" is the value.
bool component_key(const std::string& sub, std::string& key) {
  if (sub.empty()) key = "value";
  else if (sub == "tolerance_percent" || sub == "source") key = sub;
  else return false;
  return true;
}

// The settable elements of a design: its element table's rows that have a --set name
// (chain_elements: the support components it holds, the part's named internal elements and the
// elements its file declares, the stages' elements), looked up by name.
struct SetNames {
  std::vector<ChainElement> rows;
  const Part* part = nullptr;

  // The row `n` (lower case) names, with `sub` what follows its name after a '.'; null for none.
  const ChainElement* find(const std::string& n, std::string& sub) const {
    const ChainElement* best = nullptr;
    for (const ChainElement& r : rows) {
      if (r.set_name.empty()) continue;
      const std::string name = lower(r.set_name);
      if (n != name && n.rfind(name + ".", 0) != 0) continue;
      if (!best || name.size() > best->set_name.size()) {
        best = &r;
        sub = n.size() > name.size() ? n.substr(name.size() + 1) : "";
      }
    }
    return best;
  }
  // The index of the element named `name` among the part file's own elements, or -1.
  long part_element(const std::string& name) const {
    for (std::size_t i = 0; i < part->elements.size(); ++i)
      if (part->elements[i].name == name) return static_cast<long>(i);
    return -1;
  }
  // The --set names of the rows of `role`, ", "-joined.
  std::string names(ElementRole role) const {
    std::string s;
    for (const ChainElement& r : rows)
      if (r.role == role && !r.set_name.empty()) s += (s.empty() ? "" : ", ") + r.set_name;
    return s;
  }
};

// The support components the chain puts on the part's pins. A design without REXT, RNULL (or, on
// a part with the pin, CMID) has no table row for it, so these names are settable whether or
// not the table holds them: setting one adds the component, which the loader then checks.
bool support_name(const std::string& head) {
  return head == "cmid" || head == "cout" || head == "rext" || head == "rnull";
}

std::string allowed_names(const SetNames& table) {
  std::string s = "cmid, cout, rext, rnull (each also .tolerance_percent, .source), rnull.to, output, vratio_v, "
                  "opamp_supply_v";
  const std::string st = table.names(ElementRole::stage);
  if (!st.empty()) s += ", the stage elements " + st + " (each also .KEY, e.g. .tolerance_percent)";
  s += ", adc.bits, adc.min_v, adc.max_v, adc.sample_rate_hz, table.rate_jitter_dps, "
       "table.jitter_correlation_s, table.photogate_resolution_dps, part.KEY (a part-file key, "
       "e.g. part.supply_v; the part's elements " + table.names(ElementRole::internal) + ")";
  return s;
}

// An external component (cmid, cout, rext): the shorthand value stays a value; a tolerance or
// source turns it into the object form.
void set_external(json& root, const std::string& name, const std::string& key, const json& v) {
  json& ex = root["external"];
  if (!ex.is_object()) return;  // the loader reports it
  if (key == "value" && (v.is_null() || !ex.contains(name) || !ex.at(name).is_object())) {
    ex[name] = v;
    if (v.is_null()) ex.erase(name);
    return;
  }
  if (!ex.contains(name) || !ex.at(name).is_object()) {
    json obj = json::object();
    if (ex.contains(name)) obj["value"] = ex.at(name);
    ex[name] = obj;
  }
  ex[name][key] = v;
}

// A support component on the part's pins: "cmid", "cout", "rext" or "rnull", and its key.
std::string set_support(json& root, const DesignOverride& o, const std::string& head, const std::string& sub) {
  std::string key;
  if (head != "rnull") {
    if (!component_key(sub, key)) fail(o, "unknown key \"" + sub + "\" (allowed: tolerance_percent, source)");
    set_external(root, head, key, value_json(o, key == "source"));
    return "/external/" + head;
  }
  if (sub == "to") key = "to";
  else if (!component_key(sub, key)) fail(o, "unknown key \"" + sub + "\" (allowed: to, tolerance_percent, source)");
  const json v = value_json(o, key == "source" || key == "to");
  json& ex = root["external"];
  if (key == "value" && v.is_null()) {
    if (ex.is_object()) ex.erase("rnull");
  } else if (ex.is_object()) {
    if (!ex.contains("rnull") || !ex.at("rnull").is_object()) ex["rnull"] = json::object();
    ex["rnull"][key] = v;
  }
  return "/external/rnull";
}

// A key of a stage element's object (`e`, at `pointer`): "" is its value (a VCVS's gain).
std::string set_element_key(json& e, const DesignOverride& o, std::string k, const std::string& pointer) {
  if (k.empty()) k = e.value("type", "") == "vcvs" ? "gain" : "value";
  if (k == "type" || k == "name") fail(o, "the element's " + k + " cannot be changed");
  const bool text = k == "source" || k == "in_p" || k == "in_n" || k == "out";
  e[k] = value_json(o, text);
  if (e[k].is_null()) e.erase(k);
  return pointer + "/" + k;
}

// The part's object in the design (a part name becomes {"base": NAME}); null when it is neither.
json* part_object(json& root) {
  json& p = root["part"];
  if (p.is_string()) p = json{{"base", p.get<std::string>()}};
  return p.is_object() ? &p : nullptr;
}

// The row `row` of the part's array member `member` of `holder` (the part's object or its
// "core", at JSON pointer `at`), changed by the override `o`. A merge patch replaces a whole
// array, so a design that does not give the array gets the part's own, read back as the design
// writer writes it (`read_back`, which read_part reads back to the same rows), with this row changed.
template <class ReadBack>
std::string set_part_array_row(json& holder, const std::string& at, const char* member, ReadBack read_back,
                               const DesignOverride& o, const ChainElement& row) {
  json& rows = holder[member];
  if (!rows.is_array()) rows = read_back();
  const std::string pointer = at + "/" + member;
  for (std::size_t k = 0; k < rows.size(); ++k)
    if (rows[k].is_object() && lower(rows[k].value("name", "")) == lower(row.element.name)) {
      const std::string key = o.name.substr(std::min(o.name.size(), row.set_name.size() + 1));  // keys keep their case
      return set_element_key(rows[k], o, key, pointer + "/" + std::to_string(k));
    }
  return pointer;
}

// A row of the table the part holds (`row`, `sub` the rest of the name): one of its named
// internal components (part.rsen1, part.rsen2, part.rout), an element its file declares, or a
// row with a value of its own in a core it declares ("core", designs/README.md "Topology").
std::string set_part_element(json& root, const DesignOverride& o, const SetNames& table, const ChainElement& row,
                             const std::string& sub) {
  json* p = part_object(root);
  if (!p) return "/part";
  const Part& part = *table.part;
  if (table.part_element(row.element.name) >= 0)
    return set_part_array_row(*p, "/part", "elements", [&] {
      json els = json::array();
      for (const StageElement& e : part.elements) els.push_back(detail::stage_element_json(e));
      return els;
    }, o, row);
  const CoreElement* core_row = part.find_core(row.element.name);
  if (core_row && core_row->value_from == CoreValue::own && !core_row->from_internal) {
    json& core = (*p)["core"];
    if (!core.is_object()) core = json::object();
    return set_part_array_row(core, "/part/core", "elements", [&] { return detail::part_core_json(part).at("elements"); },
                              o, row);
  }
  // A named internal component: {value, tolerance_percent, source} under "internal".
  std::string key;
  if (!component_key(sub, key)) fail(o, "unknown key \"" + sub + "\" (allowed: tolerance_percent, source)");
  const std::string pkey = row.set_name.substr(std::string("part.").size());
  (*p)["internal"][pkey][key] = value_json(o, key == "source");
  return "/part/internal/" + pkey;
}

// Whether `n` (lower case) is a name apply_one takes (it may still refuse the key or the value):
// the support components, output, the top-level figures, adc.KEY, table.KEY, part.KEY and the
// rows of the design's element table. The one rule of what --set names (is_override_name).
bool known_name(const std::string& n, const SetNames& table) {
  const std::string head = n.substr(0, n.find('.'));
  if (support_name(head) || n == "output" || n == "vratio_v" || n == "opamp_supply_v") return true;
  if (head == "adc" || head == "table" || head == "part") return true;
  std::string rest;
  const ChainElement* row = table.find(n, rest);
  return row && (row->role == ElementRole::internal || row->role == ElementRole::stage);
}

// Apply one override to the root object; returns the JSON pointer it changed. The elements'
// names and where each is written come from the design's element table (`table`).
std::string apply_one(json& root, const DesignOverride& o, const SetNames& table) {
  const std::string n = lower(o.name);
  const auto dot = n.find('.');
  const std::string head = n.substr(0, dot);
  const std::string sub = dot == std::string::npos ? "" : n.substr(dot + 1);
  if (!known_name(n, table)) fail(o, "unknown name \"" + o.name + "\" (allowed: " + allowed_names(table) + ")");
  if (support_name(head)) return set_support(root, o, head, sub);
  if (n == "output") {
    root["output"] = o.value;
    return "/output";
  }
  if (n == "vratio_v" || n == "opamp_supply_v") {  // top-level figures (designs/README.md)
    root[n] = value_json(o, false);
    if (root[n].is_null()) root.erase(n);
    return "/" + n;
  }
  if (head == "adc" || head == "table") {
    if (sub.empty()) {
      if (o.value != "none") fail(o, "give a key, e.g. " + head + (head == "adc" ? ".bits" : ".rate_jitter_dps") + ", or \"none\" to remove the " + head);
      if (root.contains("simulation") && root.at("simulation").is_object()) root["simulation"].erase(head);
      return "/simulation/" + head;
    }
    json& sim = root["simulation"];
    if (!sim.is_object()) return "/simulation";
    json& sec = sim[head];
    if (sec.is_null()) sec = json::object();
    if (!sec.is_object()) return "/simulation/" + head;
    sec[sub] = value_json(o, false);
    if (sec[sub].is_null()) sec.erase(sub);
    return "/simulation/" + head + "/" + sub;
  }
  std::string rest;
  const ChainElement* row = table.find(n, rest);
  if (row && row->role == ElementRole::internal) return set_part_element(root, o, table, *row, rest);
  if (head == "part" && !sub.empty()) {
    // An element the table holds inside the part without a --set name (RSEN1 on a part without
    // CMID): written where a part file gives its components, so that the part reader says why.
    const std::string element = sub.substr(0, sub.find('.'));
    for (const ChainElement& r : table.rows)
      if (r.role == ElementRole::internal && r.set_name.empty() && lower(r.element.name) == element) {
        ChainElement named = r;
        named.set_name = "part." + element;
        return set_part_element(root, o, table, named, sub.size() > element.size() ? sub.substr(element.size() + 1) : "");
      }
  }
  if (head == "part") {  // a key of the part file (its supply, its figures)
    if (sub.empty()) fail(o, "give a part key, e.g. part.supply_v");
    json* p = part_object(root);
    if (!p) return "/part";
    const std::string psub = o.name.substr(dot + 1);  // part keys keep their case
    (*p)[psub] = value_json(o, psub == "model" || psub == "source");
    return "/part/" + psub;
  }
  if (row && row->role == ElementRole::stage && root.contains("stages") && root.at("stages").is_array()) {
    json& st = root["stages"];
    for (std::size_t i = 0; i < st.size(); ++i) {
      json& e = st[i];
      if (!e.is_object() || !e.contains("name") || !e.at("name").is_string()) continue;
      if (lower(e.at("name").get<std::string>()) != head) continue;
      return set_element_key(e, o, o.name.substr(dot == std::string::npos ? o.name.size() : dot + 1),
                             "/stages/" + std::to_string(i));
    }
  }
  fail(o, "unknown name \"" + o.name + "\" (allowed: " + allowed_names(table) + ")");
}

}  // namespace

DesignOverride parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError("set", text + ": expected NAME=VALUE (e.g. cout=27n)");
  DesignOverride o{text.substr(0, eq), text.substr(eq + 1)};
  if (o.name.empty()) throw InputError("set", text + ": the NAME before '=' is empty");
  if (o.value.empty()) throw InputError("set", text + ": the VALUE after '=' is empty (\"none\" removes an optional item)");
  return o;
}

std::string apply_overrides(const std::string& text, const std::string& origin,
                            const std::vector<DesignOverride>& overrides) {
  json root = detail::parse_json_text(text, origin);
  if (!root.is_object()) throw InputError(origin + ": the design must be a JSON object");
  const Design plain = parse_design(text, origin);
  const SetNames table{chain_elements(plain), &plain.part};
  for (const auto& o : overrides) (void)apply_one(root, o, table);
  return root.dump(2) + "\n";
}

bool is_override_name(const Design& design, const std::string& name) {
  return known_name(lower(name), SetNames{chain_elements(design), &design.part});
}

std::string override_names(const Design& design) {
  return allowed_names(SetNames{chain_elements(design), &design.part});
}

Design load_design_with(const std::string& path, const std::vector<DesignOverride>& overrides,
                        const std::vector<std::string>& part_dirs) {
  const std::string text = read_text_file(path);
  Design plain = parse_design(text, path, part_dirs);
  if (overrides.empty()) return plain;
  json root = detail::parse_json_text(text, path);
  std::vector<std::string> pointers;
  const SetNames table{chain_elements(plain), &plain.part};
  for (const auto& o : overrides) pointers.push_back(apply_one(root, o, table));
  try {
    return parse_design(root.dump(), path, part_dirs);
  } catch (const InputError& e) {
    // The JSON pointer of the bad value in this file, and the message without the file's name.
    const Location& at = e.location();
    const std::string ptr = at.file == path ? at.pointer : std::string();
    const std::string what = ptr.empty() ? std::string(e.what()) : at.in_file("").text() + ": " + e.detail();
    // The override whose key holds the bad value (the last one, if several touch it).
    for (std::size_t i = overrides.size(); i-- > 0;) {
      const std::string& p = pointers[i];
      if (!ptr.empty() && (ptr == p || ptr.rfind(p + "/", 0) == 0 || p.rfind(ptr + "/", 0) == 0))
        throw InputError("set", text_of(overrides[i]) + ": " + what);
    }
    std::string all;
    for (const auto& o : overrides) all += (all.empty() ? "" : ", ") + text_of(o);
    throw InputError("set", "with " + all + ": " + what);
  }
}

}  // namespace gyrochain
