// A stage on a node nothing else uses (see stage_nodes.hpp).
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

}  // namespace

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
      std::set<std::string> usable = {"gnd", "vs", "vref"};
      for (const PartPin& pin : design.part.pins)
        if (!pin.node.empty()) usable.insert(pin.node);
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
