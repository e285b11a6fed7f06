// The design-review sections of the report's HTML (report_sections.hpp): tables only; every
// number comes from the library's BomLine, AdcBudget and RequirementsCheck.
#include "report_sections.hpp"

#include <fmt/core.h>

namespace gyrochain::cli {

namespace {

std::string th_row(std::initializer_list<const char*> heads) {
  std::string h = "<tr>";
  for (const char* x : heads) h += std::string("<th class=\"l\">") + x + "</th>";
  return h + "</tr>\n";
}

}  // namespace

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string bom_html(const std::vector<BomLine>& bom) {
  std::string h = "<h2 id=\"bom\">Bill of materials</h2>\n<table class=\"bom\">\n" +
                  th_row({"ref", "kind", "value", "tolerance", "series", "role"});
  for (const auto& b : bom)
    h += fmt::format("<tr><td class=\"l\">{}</td><td class=\"l\">{}</td><td>{}</td><td>{}</td><td class=\"l\">{}</td>"
                     "<td class=\"l\">{}</td></tr>\n",
                     html_escape(b.ref), html_escape(b.kind), html_escape(b.value_text),
                     b.tolerance > 0.0 ? fmt::format("±{:g} %", b.tolerance * 100.0) : std::string("–"),
                     b.series.empty() ? std::string("–") : html_escape(b.series), html_escape(b.role));
  return h + "</table>\n";
}

}  // namespace gyrochain::cli
