// Design-file writer: the inverse of parse_design (designs/README.md). A written design loads
// back into the same Design, value for value; a shipped part is written as its name and what
// differs from its file, any other part in full.
#include <cctype>
#include <cmath>

#include <nlohmann/json.hpp>

#include "gyrochain/chain.hpp"
#include "gyrochain/design.hpp"
#include "part_reader.hpp"

namespace gyrochain {

namespace {

using nlohmann::ordered_json;

// A relative tolerance as the file's percent. Percent p is read back as p/100; the loop nudges
// p by an ulp where t*100 does not divide back to t, so a tolerance that came from a percent
// round-trips exactly (any other comes back within an ulp: not every double is some p/100).
double percent_of(double tolerance) {
  double p = tolerance * 100.0;
  for (int i = 0; i < 4 && p / 100.0 != tolerance; ++i)
    p = std::nextafter(p, p / 100.0 < tolerance ? HUGE_VAL : -HUGE_VAL);
  return p;
}

// Sensitivity is stored in mV/(deg/s) and read back as mV * 1e-3; the same round trip.
double millivolts_of(double volts) {
  double mv = volts * 1e3;
  for (int i = 0; i < 4 && mv * 1e-3 != volts; ++i)
    mv = std::nextafter(mv, mv * 1e-3 < volts ? HUGE_VAL : -HUGE_VAL);
  return mv;
}

ordered_json component_json(const Component& c) {
  ordered_json j;
  j["value"] = c.value;
  j["tolerance_percent"] = percent_of(c.tolerance);
  if (!c.source.empty()) j["source"] = c.source;
  return j;
}

std::string lower_name(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The part file's "core" (designs/README.md, "Topology"), which read_core reads back to the same rows.
ordered_json core_json(const Part& p) {
  ordered_json rows = ordered_json::array();
  for (const CoreElement& e : p.core) {
    ordered_json j;
    j["name"] = e.name;
    j["type"] = detail::core_kind_word(e.kind);
    j["nodes"] = e.nodes;
    const bool own = e.value_from == CoreValue::own && !e.from_internal;
    if (e.from_internal) {
      j["value"] = "internal";
    } else if (!own) {
      j["value"] = to_string(e.value_from);
    } else if (e.kind != StageKind::opamp) {
      j["value"] = e.component.value;
      j["tolerance_percent"] = percent_of(e.component.tolerance);
    }
    if (own && !e.component.source.empty()) j["source"] = e.component.source;
    if (e.role != CoreRole::internal) j["role"] = to_string(e.role);
    if (!e.set_name.empty()) j["set"] = e.set_name;
    rows.push_back(std::move(j));
  }
  ordered_json c;
  c["source"] = p.core_source;
  c["closed_form"] = p.core_closed_form;
  if (!p.core_rail_nodes.empty()) c["rail_nodes"] = p.core_rail_nodes;
  c["elements"] = std::move(rows);
  return c;
}

ordered_json spread_json(const Spread& s, double scale_back) {
  auto one = [scale_back](const std::optional<double>& x) {
    return x ? ordered_json(scale_back == 1e3 ? millivolts_of(*x) : *x) : ordered_json(nullptr);
  };
  return ordered_json::array({one(s.min), one(s.typ), one(s.max)});
}

// The ADXRS6xx keys (designs/README.md). A ratiometric part's figures are held at the design's
// VRATIO (Eq. 1.13), so they are written with vratio_ref_v = vratio_v: they read back unscaled.
void write_6xx_keys(ordered_json& j, const Part& p, const std::optional<double>& vratio_v) {
  if (!p.external_mid_capacitor()) {  // the part reader's "cmid_pin": false
    j["cmid_pin"] = false;
    j["bandwidth_limit_hz"] = p.bandwidth_limit_hz;
  }
  if (p.ratiometric) {
    j["ratiometric"] = true;
    j["vratio_ref_v"] = vratio_v ? *vratio_v : p.vratio_ref_v;
    j["vratio_min_v"] = p.vratio_min_v;
    j["vratio_max_v"] = p.vratio_max_v;
  }
  if (p.range_typ_dps) j["range_typ_dps"] = *p.range_typ_dps;
  if (p.self_test)
    j["self_test"] = {{"st1_mv", spread_json(p.self_test->st1_v, 1e3)},
                      {"st2_mv", spread_json(p.self_test->st2_v, 1e3)},
                      {"source", p.self_test->source}};
  if (p.temp_output) {
    const TempOutput& t = *p.temp_output;
    // Two equal loads of 2 R_T give back R_T exactly (Eq. 1.15).
    j["temp_output"] = {{"v_at_25c", spread_json(t.v_at_25c, 1.0)},
                        {"mv_per_c", millivolts_of(t.v_per_k)},
                        {"r_to_vs_ohm", 2.0 * t.r_out_ohm},
                        {"r_to_gnd_ohm", 2.0 * t.r_out_ohm},
                        {"source", t.source}};
  }
}

ordered_json stage_json(const StageElement& e);

ordered_json part_json(const Part& p, const std::optional<double>& vratio_v) {
  ordered_json j;
  j["model"] = p.model;
  if (!p.source.empty()) j["source"] = p.source;
  j["supply_v"] = p.supply_v;
  j["vref_v"] = p.vref_v;
  j["sensitivity_mv_per_dps"] = millivolts_of(p.sensitivity_v_per_dps);
  j["sensitivity_tolerance_percent"] = percent_of(p.sensitivity_tolerance);
  j["null_v"] = p.null_v;
  j["null_tolerance_v"] = p.null_tolerance_v;
  j["output_min_v"] = p.output_min_v;
  j["output_max_v"] = p.output_max_v;
  j["noise_density_dps_per_rthz"] = p.noise_density_dps_per_rthz;
  j["range_dps"] = p.range_dps;
  j["rate_limit_dps"] = p.rate_limit_dps;
  j["bias_instability_dps"] = p.bias_instability_dps;
  j["bias_floor_tau_max_s"] = p.bias_floor_tau_max_s;
  j["rate_random_walk_dps_per_rt_s"] = p.rate_random_walk_dps_per_rt_s;
  j["null_tempco_v_per_k"] = p.null_tempco_v_per_k;
  j["sensitivity_tempco_percent_per_k"] = p.sensitivity_tempco_percent_per_k;
  j["null_tempco2_v_per_k2"] = p.null_tempco2_v_per_k2;
  j["sensitivity_tempco2_percent_per_k2"] = p.sensitivity_tempco2_percent_per_k2;
  j["nonlinearity_percent_fs"] = p.nonlinearity_percent_fs;
  write_6xx_keys(j, p, vratio_v);
  // The internal components need a source; a part built in code may have none.
  auto internal = [](const Component& c) {
    ordered_json cj = component_json(c);
    if (c.source.empty()) cj["source"] = "unstated";
    return cj;
  };
  // The core's own values, by row (a part without CMID's model RSEN are rebuilt on reading, Eq. 1.12).
  ordered_json in = ordered_json::object();
  for (const CoreElement& e : p.core)
    if (e.from_internal) in[lower_name(e.name)] = internal(e.component);
  if (!in.empty()) j["internal"] = in;
  if (p.core_declared) j["core"] = core_json(p);
  if (!p.elements.empty()) {  // the part's own elements (designs/README.md, "Topology")
    ordered_json el = ordered_json::array();
    for (const auto& e : p.elements) el.push_back(stage_json(e));
    j["elements"] = el;
  }
  if (!p.support_unconfirmed.empty()) {  // the application circuit's parts (designs/README.md, "Support parts")
    j["support"] = {{"unconfirmed", p.support_unconfirmed}};
  } else if (!p.support.empty()) {
    ordered_json parts = ordered_json::array();
    for (const SupportPart& s : p.support) {
      ordered_json q;
      q["ref"] = s.ref;
      q["kind"] = to_string(s.kind);
      if (s.kind == SupportKind::capacitor) q["value"] = s.value;
      if (s.tolerance) q["tolerance_percent"] = *s.tolerance * 100.0;
      q["pins"] = s.pins;
      q["role"] = s.role;
      q["source"] = s.source;
      if (s.max_v) {
        q["max_v"] = *s.max_v;
        q["max_v_source"] = s.max_v_source;
      }
      parts.push_back(q);
    }
    j["support"] = {{"source", p.support_source}, {"parts", parts}};
  }
  if (p.pin_table) {  // the package's pins (designs/README.md, "Pins")
    ordered_json rows = ordered_json::array();
    for (const PackagePin& pin : p.pin_table->pins) {
      ordered_json row = {{"number", pin.number}, {"name", pin.name}, {"function", pin.function}};
      if (!pin.node.empty()) row["node"] = pin.node;
      if (!pin.source.empty()) row["source"] = pin.source;
      if (!pin.unconfirmed.empty()) row["unconfirmed"] = pin.unconfirmed;
      rows.push_back(row);
    }
    j["pins"] = {{"package", p.pin_table->package}, {"source", p.pin_table->source}, {"table", rows}};
  }
  return j;
}

// The "part" member: a shipped part by name, with only the keys that differ from its file (a
// merge patch, designs/README.md "Part"), so that info shows the part as the file gives it. A
// ratiometric part away from its file's VRATIO whose own figures were changed is written in full at
// its VRATIO (vratio_ref_v = vratio_v): a key-by-key patch would be scaled again on reading.
ordered_json part_member_json(const Part& p, const std::optional<double>& vratio_v) {
  ordered_json full = part_json(p, vratio_v);
  if (p.shipped_name.empty()) return full;
  const std::optional<Part> base = detail::read_shipped_part(p.shipped_name, vratio_v);
  if (!base) return full;
  const ordered_json from_file = part_json(*base, vratio_v);
  ordered_json patch = ordered_json::object();
  for (const auto& [key, value] : full.items())
    if (!from_file.contains(key) || from_file.at(key) != value) patch[key] = value;
  for (const auto& [key, value] : from_file.items())
    if (!full.contains(key)) patch[key] = nullptr;
  if (patch.empty()) return p.shipped_name;
  if (p.ratiometric && vratio_v && *vratio_v != p.vratio_ref_v) return full;
  ordered_json j = {{"base", p.shipped_name}};
  for (const auto& [key, value] : patch.items()) j[key] = value;
  return j;
}

const char* stage_type(StageKind kind) {
  switch (kind) {
    case StageKind::resistor: return "resistor";
    case StageKind::capacitor: return "capacitor";
    case StageKind::vsource: return "vsource";
    case StageKind::isource: return "isource";
    case StageKind::vcvs: return "vcvs";
    case StageKind::opamp: return "opamp";
  }
  return "resistor";
}

ordered_json stage_json(const StageElement& e) {
  ordered_json j;
  j["type"] = stage_type(e.kind);
  j["name"] = e.name;
  switch (e.kind) {
    case StageKind::vcvs:
      j["nodes"] = {e.nodes.at(0), e.nodes.at(1)};
      j["control"] = {e.nodes.at(2), e.nodes.at(3)};
      j["gain"] = e.gain;
      break;
    case StageKind::opamp:
      j["in_p"] = e.nodes.at(0);
      j["in_n"] = e.nodes.at(1);
      j["out"] = e.nodes.at(2);
      if (!e.model.empty()) j["model"] = e.model;  // its figures are written out too: they override (Eq. 10.1)
      if (e.gain != 0.0) j["gain"] = e.gain;
      if (e.gbw_hz != 0.0) j["gbw_hz"] = e.gbw_hz;
      if (e.swing_min_v) j["swing_min_v"] = *e.swing_min_v;
      if (e.swing_max_v) j["swing_max_v"] = *e.swing_max_v;
      if (e.cm_min_v) j["cm_min_v"] = *e.cm_min_v;
      if (e.cm_max_v) j["cm_max_v"] = *e.cm_max_v;
      if (e.offset_v) j["offset_v"] = *e.offset_v;
      if (e.offset_drift_v_per_k) j["offset_drift_v_per_k"] = *e.offset_drift_v_per_k;
      if (e.noise_v_per_rthz) j["noise_v_per_rthz"] = *e.noise_v_per_rthz;
      break;
    default:
      j["nodes"] = e.nodes;
      j["value"] = e.value;
      j["tolerance_percent"] = percent_of(e.tolerance);
      if (e.rate_gain != 0.0) j["rate_gain"] = e.rate_gain;
      break;
  }
  if (!e.source.empty()) j["source"] = e.source;
  return j;
}

ordered_json simulation_json(const SimulationSpec& s) {
  ordered_json j = ordered_json::object();
  if (s.adc) {
    j["adc"] = {{"bits", s.adc->bits},
                {"min_v", s.adc->min_v},
                {"max_v", s.adc->max_v},
                {"sample_rate_hz", s.adc->sample_rate_hz}};
  }
  const TableSpec none;
  if (s.table.rate_jitter_dps != none.rate_jitter_dps ||
      s.table.jitter_correlation_s != none.jitter_correlation_s ||
      s.table.photogate_resolution_dps != none.photogate_resolution_dps) {
    j["table"] = {{"rate_jitter_dps", s.table.rate_jitter_dps},
                  {"jitter_correlation_s", s.table.jitter_correlation_s},
                  {"photogate_resolution_dps", s.table.photogate_resolution_dps}};
  }
  return j;
}

}  // namespace

nlohmann::json detail::stage_element_json(const StageElement& element) {
  return nlohmann::json(stage_json(element));  // the same values, keys in the reader's (sorted) order
}

nlohmann::json detail::part_core_json(const Part& part) {
  return nlohmann::json(core_json(part));  // the same rows, keys in the reader's (sorted) order
}

std::string design_json(const Design& design) {
  ordered_json j;
  j["name"] = design.name;
  if (!design.description.empty()) j["description"] = design.description;
  j["part"] = part_member_json(design.part, design.vratio_v);
  if (design.vratio_v) j["vratio_v"] = *design.vratio_v;
  if (design.opamp_supply_v) j["opamp_supply_v"] = *design.opamp_supply_v;
  // The support components on the part's pins, as the element table has them (chain.hpp): each
  // external row under its --set name, so an element added to the table is written with no edit
  // here. RNULL's rail is the one key beside the component's.
  ordered_json ex = ordered_json::object();
  for (const ChainElement& r : chain_elements(design)) {
    if (r.role != ElementRole::external) continue;
    ordered_json c = component_json(Component{r.element.value, r.tolerance, r.source});
    if (r.set_name == "rnull") c["to"] = to_string(design.rnull_to);
    ex[r.set_name] = c;
  }
  j["external"] = ex;
  if (!design.stages.empty()) {
    ordered_json st = ordered_json::array();
    for (const auto& e : design.stages) st.push_back(stage_json(e));
    j["stages"] = st;
  }
  j["output"] = design.output;
  const ordered_json sim = simulation_json(design.simulation);
  if (!sim.empty()) j["simulation"] = sim;
  if (!design.distributions.empty()) {
    ordered_json dj = ordered_json::object();
    for (const auto& nd : design.distributions)
      dj[nd.first] = nd.second.kind == DistributionKind::uniform
                         ? ordered_json("uniform")
                         : ordered_json{{"type", "normal"}, {"k", nd.second.k_sigma}};
    j["distributions"] = dj;
  }
  if (design.series)  // the series `design` was asked for, which the BOM names
    j["series"] = {{"resistor", to_string(design.series->resistor)}, {"capacitor", to_string(design.series->capacitor)}};
  return j.dump(2) + "\n";
}

}  // namespace gyrochain
