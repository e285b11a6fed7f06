// The checks of a design's stage nodes (see stage_nodes.hpp): a stage on a node inside the part, and
// a stage on a node nothing else uses.
#include "stage_nodes.hpp"

#include <map>
#include <set>

#include "gyrochain/error.hpp"

namespace gyrochain::detail {

namespace {

// The design file's field of a stage's k-th node (designs/README.md, "Stages").
std::string node_field(const StageElement& e, std::size_t k) {
  if (e.kind == StageKind::opamp) {
    static const char* const names[] = {"in_p", "in_n", "out"};
    if (k < 3) return names[k];
  }
  return "nodes/" + std::to_string(k);
}

// The nodes where a stage reaches the part: the rails gnd, vs, vref and the part's pins' nodes
// (designs/README.md, "Topology"). Both checks below start from this set.
std::set<std::string> part_reach_nodes(const Part& p) {
  std::set<std::string> nodes = {"gnd", "vs", "vref"};
  for (const PartPin& pin : p.pins)
    if (!pin.node.empty()) nodes.insert(pin.node);
  return nodes;
}

}  // namespace

void refuse_internal_node_clash(const Design& design) {
  const Part& p = design.part;
  // A core's rail node (RNULL's, "rail_nodes") is gnd or vs in the chain, not a node of the part's.
  std::set<std::string> open = part_reach_nodes(p);
  open.insert(p.core_rail_nodes.begin(), p.core_rail_nodes.end());
  struct Row {
    std::string name;
    Location where;
  };
  std::map<std::string, Row> inside;  // node -> the first of the part's rows on it
  for (const CoreElement& e : p.core)
    for (const std::string& n : e.nodes)
      if (!open.count(n)) inside.emplace(n, Row{e.name, e.where});
  for (const StageElement& e : p.elements)
    for (const std::string& n : e.nodes)
      if (!open.count(n)) inside.emplace(n, Row{e.name, Location{}});
  for (std::size_t i = 0; i < design.stages.size(); ++i)
    for (const std::string& n : design.stages[i].nodes) {
      const auto it = inside.find(n);
      if (it == inside.end()) continue;
      const Row& row = it->second;
      const std::string in = row.where.file.empty() ? "its element " + row.name + " (the part file's \"elements\")"
                                                    : "its core row " + row.name + " (" + row.where.text() + ")";
      throw InputError(Location{.file = design.file.empty() ? design.name : design.file,
                                .pointer = "/stages/" + std::to_string(i) + "/nodes"},
                       "stage " + design.stages[i].name + " is on node \"" + n + "\", inside the part " + p.model +
                           ": " + in + " uses it; rename the node in the stage or in the part (a stage reaches the "
                           "part only at its pins' nodes and the rails gnd, vs, vref)");
    }
}

void refuse_dangling_stage_nodes(const Design& design, const Netlist& net, const std::string& where) {
  std::map<std::string, int> terminals;  // node -> element terminals on it, the whole netlist's
  for (const Element& e : net.elements())
    for (const std::string& n : e.nodes) ++terminals[n];
  const auto open = [&](const std::string& n) {
    return n == "gnd" || n == "vs" || n == "vref" || n == design.output || terminals[n] != 1;
  };
  for (std::size_t i = 0; i < design.stages.size(); ++i) {
    const StageElement& s = design.stages[i];
    for (std::size_t k = 0; k < s.nodes.size(); ++k) {
      if (open(s.nodes[k])) continue;
      // The nodes a stage may use: the rails, the part's pins' nodes, the other stages' nodes
      // (not a node inside the part: make_chain refuses a stage there).
      std::set<std::string> usable = part_reach_nodes(design.part);
      for (const StageElement& t : design.stages)
        for (const std::string& n : t.nodes)
          if (n != s.nodes[k]) usable.insert(n);
      std::string others;
      for (const std::string& n : usable) others += (others.empty() ? "" : ", ") + n;
      throw InputError(Location{.file = where, .pointer = "/stages/" + std::to_string(i) + "/" + node_field(s, k)},
                       "stage " + s.name + " is on node \"" + s.nodes[k] +
                           "\", which nothing else in the chain uses, so the stage reaches nothing there: put it "
                           "on one of the chain's nodes (" + others + ")");
    }
  }
}

}  // namespace gyrochain::detail
