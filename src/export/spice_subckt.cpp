// The `spice-subckt` export: the chain (the part's model and the external components) as an
// ngspice subcircuit library, for the KiCad symbols' Spice_* fields and a user's own decks
// (docs/file-formats.md, "spice-subckt").
#include <algorithm>
#include <cctype>

#include <fmt/format.h>

#include "formats.hpp"
#include "gyrochain/chain.hpp"
#include "gyrochain/netlist.hpp"
#include "gyrochain/spice.hpp"
#include "gyrochain/version.hpp"

namespace gyrochain::detail {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A name a node of the netlist does not have (SPICE nodes are case-insensitive).
std::string free_node(const Netlist& net, std::string name) {
  for (;;) {
    bool clash = false;
    for (const std::string& n : net.nodes()) clash = clash || lower(n) == name;
    if (!clash) return name;
    name += "_";
  }
}

}  // namespace

std::string spice_subckt_name(const Design& d) {
  std::string n = "gyrochain_";
  for (char c : d.name) n += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(static_cast<unsigned char>(c))) : '_';
  return n;
}

std::vector<std::string> spice_subckt_ports(const Chain& c) {
  const Design& d = c.design();
  const Netlist& net = c.netlist();
  std::vector<std::string> ports = {"rate", lower(d.output)};
  if (lower(d.output) != "rateout") ports.push_back("rateout");
  ports.push_back(free_node(net, "com"));
  return ports;
}

std::string spice_lib_file_name(const Design& d) { return spice_subckt_name(d) + ".lib"; }

namespace {

bool part_element(const Element& e) { return e.origin.empty(); }

// The ports of the part alone: the nodes its own elements share with the design's components,
// in the order its elements reach them, ground last.
std::vector<std::string> part_ports(const Netlist& net) {
  std::vector<std::string> ports;
  for (const Element& e : net.elements())
    if (part_element(e))
      for (const std::string& n : e.nodes) {
        if (n == "gnd" || std::find(ports.begin(), ports.end(), n) != ports.end()) continue;
        bool shared = false;
        for (const Element& o : net.elements())
          shared = shared || (!part_element(o) && std::find(o.nodes.begin(), o.nodes.end(), n) != o.nodes.end());
        if (shared) ports.push_back(n);
      }
  ports.push_back("gnd");
  return ports;
}

bool sheet_subcircuit(const Element& e) {
  if (part_element(e) || e.kind == ElementKind::resistor || e.kind == ElementKind::capacitor) return false;
  // A V or I of a fixed value is a primitive; one the rate drives ("rate_gain") is a subcircuit
  // with the rate inside, as the part's.
  if (e.kind == ElementKind::vsource || e.kind == ElementKind::isource) return e.rate_gain != 0.0;
  return true;
}

}  // namespace

std::vector<SheetModel> spice_sheet_models(const Chain& c) {
  const Design& d = c.design();
  const Netlist& net = c.netlist();
  std::vector<SheetModel> out = {{"U1", spice_subckt_name(d) + "_u1", part_ports(net)}};
  for (const Element& e : net.elements())
    if (sheet_subcircuit(e)) out.push_back({e.name, spice_subckt_name(d) + "_" + lower(e.name), e.nodes});
  return out;
}

namespace {

// The subcircuits of the kicad-sch symbols: the part alone, its rate a parameter, and each stage
// element the sheet cannot write as a primitive. The part's ground is its port com; a stage
// element's ideal op-amp drives from SPICE node 0, the sheet's ground.
std::string sheet_subckts(const Chain& c, double ideal_gain) {
  const Design& d = c.design();
  const Netlist& net = c.netlist();
  std::string s = "*\n* the subcircuits the kicad-sch export's symbols name (Spice_Model, Spice_Lib_File " +
                  spice_lib_file_name(d) + "):\n";
  for (const SheetModel& m : spice_sheet_models(c)) {
    Netlist one;
    SpiceNodeMap node;
    node.ground = "0";
    node.rate_ref = "0";
    std::string ports;
    if (m.ref == "U1") {
      for (const std::string& n : m.nodes) ports += " " + (n == "gnd" ? std::string("com") : lower(n));
      for (const Element& e : net.elements())
        if (part_element(e)) one.add(e);
      node.ground = node.rate_ref = "com";
      node.opamp_ref = one.has_node("vref") ? "vref" : "com";
      s += fmt::format("* {}: the {} alone (U1); params: rate_dps, the input rate in deg/s (DC; AC 1 per deg/s)\n",
                       m.model, d.part.model);
      s += fmt::format(".subckt {}{} params: rate_dps=0\n", m.model, ports);
      s += "VRATE rate com DC {rate_dps} AC 1\n";
    } else {
      // Ports p1..pn, the element's pins in order (two may be on one net outside, as a follower's).
      Element e = net.element(m.ref);
      for (std::size_t i = 0; i < e.nodes.size(); ++i) {
        e.nodes[i] = "p" + std::to_string(i + 1);
        ports += " " + e.nodes[i];
      }
      one.add(e);
      node.opamp_ref = "0";
      if (e.rate_gain != 0.0) {  // a source the rate drives: the rate inside, as in U1
        s += fmt::format("* {}: the stage element {} alone, driven by the rate; params: rate_dps, the input rate in "
                         "deg/s (DC; AC 1 per deg/s)\n",
                         m.model, m.ref);
        s += fmt::format(".subckt {}{} params: rate_dps=0\n", m.model, ports);
        s += "VRATE rate 0 DC {rate_dps} AC 1\n";
      } else {
        s += fmt::format("* {}: the stage element {} alone\n", m.model, m.ref);
        s += fmt::format(".subckt {}{}\n", m.model, ports);
      }
    }
    s += spice_element_lines(one, node, ideal_gain);
    s += fmt::format(".ends {}\n", m.model);
  }
  return s;
}

std::string spice_subckt(const ExportRequest& r) {
  const Design& d = r.design();
  const Netlist& net = r.chain.netlist();
  const std::vector<std::string> ports = spice_subckt_ports(r.chain);
  SpiceNodeMap node;
  node.ground = ports.back();
  node.rate_ref = ports.back();
  // Ideal op-amps drive from VREF, where the chain's signals sit, as in the `spice` deck: the
  // 1/gain error then scales with the swing from VREF (docs/simulation.md, "ngspice").
  node.opamp_ref = net.has_node("vref") ? "vref" : ports.back();
  const std::string name = spice_subckt_name(d);
  // Inside a subcircuit VREF cannot be node 0 as in the `spice` deck, so a VCVS's input
  // difference is taken between two node voltages near 2.5 V: at a gain of 1e12 their rounding
  // (about 1e-15 V) moved the null by 0.5 mV. At 1e8 both the rounding and the finite gain's
  // error are near 1e-7 (relative, and V).
  constexpr double ideal_gain = 1e8;
  std::string s;
  s += fmt::format("* {}: the {} chain of the design {} as an ngspice subcircuit\n", name, d.part.model, d.name);
  s += fmt::format("* written by gyrochain {} (export --format spice-subckt) on {} from {}\n", version, r.date,
                   r.design_file);
  s += "* inside: the part's model (demodulator source, RSEN1, RSEN2, ROUT, the SUMJ op-amp, VREF,\n"
       "* the supply) and the design's external components and stages, as `gyrochain spice` writes them\n";
  s += "* ports:\n*   rate     input: its voltage from the last port, in V, stands for the rate in deg/s\n";
  s += fmt::format("*   {:<8} the design's output node\n", ports[1]);
  if (ports.size() == 4) s += "*   rateout  the part's RATEOUT pin\n";
  s += fmt::format("*   {:<8} the chain's ground (0 V); the subcircuit's own supply and VREF are inside\n", ports.back());
  s += fmt::format("* ideal op-amps are VCVS of gain {:g} (errors near 1e-7 of the ideal; the `spice` deck uses 1e12 from VREF)\n", ideal_gain);
  if (!d.part.external_mid_capacitor())  // theory Eq. 1.12
    s += fmt::format("* no CMID pin: RSEN1, CMID, RSEN2 model the internal demodulator low-pass at {:g} Hz\n",
                     d.part.bandwidth_limit_hz);
  std::string port_list;
  for (const std::string& p : ports) port_list += " " + p;
  s += fmt::format("* use: .include this file; X1{} {}\n", port_list, name);
  s += fmt::format(".subckt {}{}\n", name, port_list);
  s += spice_element_lines(net, node, ideal_gain);
  s += fmt::format(".ends {}\n", name);
  s += sheet_subckts(r.chain, ideal_gain);
  return s;
}

}  // namespace

ExportFormat spice_subckt_format() {
  return {"spice-subckt",
          "ngspice subcircuit library: the part's model and the external components, ports rate, the output node, "
          "rateout (when it is not the output) and com",
          ".lib", {}, spice_subckt};
}

}  // namespace gyrochain::detail
