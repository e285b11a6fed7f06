// The figures of `gyrochain report`: each figure's CSV and gnuplot script, written from the
// report's data (build_report, src/report.cpp), and the SVGs gnuplot renders from them, inlined in
// the HTML with their captions.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "gyrochain/design.hpp"
#include "gyrochain/report.hpp"

namespace gyrochain::cli {

/// A figure: its CSV, its gnuplot script and (when gnuplot ran) its SVG.
struct ReportFigure {
  std::string name;       ///< file stem
  std::string title;      ///< caption title
  std::string caption;    ///< what it shows
  bool rendered = false;  ///< gnuplot made name.svg
};

/// What the report's writers share: the directory they write into, the figures they add and the
/// notes for the HTML and report.json.
struct ReportOutput {
  std::filesystem::path dir;
  std::vector<ReportFigure> figures;
  std::vector<std::string> notes;
};

/// Write text to a file as it is.
/// @throws InputError naming the path when it cannot be written.
void write_text(const std::filesystem::path& path, const std::string& text);

/// Write every figure's CSV and gnuplot script into out.dir and add the figures to out.figures, in
/// the report's order: the Bode plot, the step, the calibration's three (paper Fig. 5 and 6, the
/// residuals), the Allan deviation (when the report has one), the tolerance histograms and the
/// tolerance contributions (when there are any).
void write_report_figures(ReportOutput& out, const Design& design, const Report& report);

/// Whether gnuplot is on the PATH.
bool have_gnuplot();

/// Render each figure of out with gnuplot (when `gnuplot`, and marks it rendered when its SVG was
/// made) and return the figures' HTML: the inlined SVG, or a note of what is missing, with the
/// caption. Without gnuplot, adds a note saying so to out.notes.
std::string render_report_figures(ReportOutput& out, bool gnuplot);

}  // namespace gyrochain::cli
