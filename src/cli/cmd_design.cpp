// `gyrochain design REQ.json [--out DESIGN.json] [--json]`: a complete chain chosen for a
// requirements file, verified on the netlist, with its requirements table, yield and BOM.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string_view>

#include <fmt/core.h>

#include "commands.hpp"
#include "common.hpp"
#include "gyrochain/bom.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/requirements.hpp"
#include "gyrochain/synthesis.hpp"
#include "gyrochain/units.hpp"
#include "json_out.hpp"
#include "progress.hpp"
#include "present/requests.hpp"

namespace gyrochain::cli {

using namespace gyrochain::present;  // the presentation layer's builders (json_out.hpp)

namespace {

struct DesignOptions {
  std::string requirements;
  std::string out;
  bool json = false;
};

std::string percent_text(double tolerance) {
  return tolerance > 0.0 ? fmt::format("{:g} %", tolerance * 100.0) : std::string("-");
}

std::string synthesis_text(const Requirements& req, const Synthesis& s, const std::vector<BomLine>& bom,
                           const std::string& out) {
  std::string t;
  t += fmt::format("requirements  {} ({})\n", req.file, req.part.model);
  t += fmt::format("design        {}, output node {}{}\n", s.design.name, s.design.output,
                   out.empty() ? "" : ", written to " + out);
  t += "\nchoices\n";
  for (const auto& c : s.choices) t += fmt::format("  {:<18} {}\n  {:<18} {}\n", to_string(c.part), c.choice, "", c.reason);
  std::size_t width = 11;
  for (const auto& r : s.check.rows) width = std::max(width, r.requirement.size());
  t += fmt::format("\n{:<{}} {:>12} {:>10}  {}\n", "requirement", width, "achieved", "margin", "result");
  for (const auto& r : s.check.rows)
    t += fmt::format("{:<{}} {:>12.6g} {:>+10.4g}  {}\n", r.requirement, width, r.achieved, r.margin, r.pass ? "pass" : "FAIL");
  t += fmt::format("\nyield         {:.2f} % (95 % interval {:.2f} to {:.2f} %; target {:g} %), {} trials, seed {}\n",
                   s.check.yield_percent, s.check.yield_low_percent, s.check.yield_high_percent,
                   req.yield_target_percent, s.check.yield_trials, s.check.yield_seed);
  // Each column as wide as its longest entry: an op-amp's "A0 100000, GBW 1 MHz" broke a fixed width.
  std::size_t ref_w = 3, kind_w = 4, value_w = 5, series_w = 6;
  for (const auto& b : bom) {
    ref_w = std::max(ref_w, b.ref.size());
    kind_w = std::max(kind_w, std::string_view(to_string(b.kind)).size());
    value_w = std::max(value_w, b.value_text.size());
    series_w = std::max(series_w, series_name(b).size());
  }
  t += fmt::format("\nbill of materials\n{:<{}} {:<{}} {:>{}} {:>9} {:<{}} {}\n", "ref", ref_w, "kind", kind_w, "value",
                   value_w, "tol", "series", series_w, "role");
  for (const auto& b : bom)
    t += fmt::format("{:<{}} {:<{}} {:>{}} {:>9} {:<{}} {}\n", b.ref, ref_w, to_string(b.kind), kind_w, b.value_text, value_w,
                     b.tolerance_given ? percent_text(b.tolerance) : "not given", b.series ? to_string(*b.series) : "-",
                     series_w, !b.dielectric ? b.role : fmt::format("{}; {}, {}", b.role, to_string(*b.dielectric), b.voltage_text));
  std::string why_no_budget;
  if (const auto eb = present::design_error_budget(s, why_no_budget))  // Eqs. 10.3-10.8
    t += "\n" + present::error_budget_text(*eb);
  for (const auto& w : s.warnings) t += "warning: " + w + "\n";
  for (const auto& w : s.check.warnings) t += "warning: " + w + "\n";
  if (!why_no_budget.empty()) t += "warning: " + why_no_budget + "\n";
  return t;
}

// The written design names its requirements file relative to its own folder, so the two can move
// together (issue 27: an absolute path was stored when one was given).
Design with_requirements_relative(Design d, const std::string& requirements, const std::string& out) {
  namespace fs = std::filesystem;
  if (out == "-" || requirements.empty()) return d;
  std::error_code ec;
  const fs::path from = fs::absolute(fs::path(out), ec).parent_path();
  const fs::path rel = fs::absolute(fs::path(requirements), ec).lexically_normal().lexically_relative(from.lexically_normal());
  const std::string named = "from " + requirements;
  const auto pos = d.description.find(named);
  if (!ec && !rel.empty() && pos != std::string::npos) d.description.replace(pos + 5, requirements.size(), rel.generic_string());
  return d;
}

void run_design(const DesignOptions& o) {
  if (!o.out.empty()) check_output_path(o.out);
  const Requirements req = load_requirements(o.requirements);
  // The best design found may still miss a requirement: run_design says which, by how much, and
  // nothing is written.
  Synthesis s;
  {
    TerminalProgress progress("design: yield", "trials");  // on a terminal only
    s = present::run_design(req, [&progress](long long done, long long total) { progress.update(done, total); });
  }
  // The series the requirements asked for is the one the BOM names (issue 27): the synthesis'
  // design records it (Design::series), and bill_of_materials names it.
  const std::vector<BomLine> bom = bill_of_materials(s.design);
  if (!o.out.empty()) write_design_file(o.out, with_requirements_relative(s.design, req.file, o.out));
  const std::string summary = o.json ? synthesis_json(req, s, bom, o.out).dump(2) + "\n"
                                     : synthesis_text(req, s, bom, o.out == "-" ? "stdout" : o.out);
  // With --out - stdout holds the design file alone (to pipe or redirect); the summary goes to
  // stderr.
  if (o.out == "-") {
    std::fwrite(summary.data(), 1, summary.size(), stderr);
  } else {
    print(summary);
  }
}

}  // namespace

void setup_design(CLI::App& app) {
  auto opt = std::make_shared<DesignOptions>();
  CLI::App* sub = app.add_subcommand("design", "Choose and verify a complete chain for a requirements file");
  sub->add_option("requirements", opt->requirements, "Requirements file (JSON, designs/requirements/)")->required();
  sub->add_option("--out", opt->out,
                  "Write the design file here (only when every requirement passes); - writes it to stdout and "
                  "the summary to stderr");
  sub->add_flag("--json", opt->json, "Print one JSON object");
  sub->callback([opt] { run_design(*opt); });
}

}  // namespace gyrochain::cli
