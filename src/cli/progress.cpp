// Progress on a terminal (progress.hpp).
#include "progress.hpp"

#include <cstdio>
#include <unistd.h>

#include "csv.hpp"

namespace gyrochain::cli {

TerminalProgress::TerminalProgress(std::string label, std::string unit, bool quiet)
    : label_(std::move(label)), unit_(std::move(unit)), on_(!quiet && ::isatty(STDERR_FILENO) == 1) {}

TerminalProgress::~TerminalProgress() { clear(); }

void TerminalProgress::clear() {
  if (drawn_) std::fputs("\r\033[K", stderr);
  drawn_ = false;
}

void TerminalProgress::update(long long done, long long total) {
  if (!on_ || total <= 0) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && done < total && now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  drawn_ = true;
  std::fprintf(stderr, "\r\033[K%s: %lld %% (%lld of %lld %s)", label_.c_str(), 100 * done / total, done, total,
               unit_.c_str());
  std::fflush(stderr);
}

CsvReadProgressLine::CsvReadProgressLine(std::string label, bool quiet) : label_(std::move(label)), quiet_(quiet) {
  set_csv_read_progress([this](const std::string& path, long long done, long long total) {
    constexpr long long mb = 1000000;
    if (total < 8 * mb) return;
    if (!line_ || path != path_) {
      path_ = path;
      line_ = std::make_unique<TerminalProgress>(label_ + ": reading " + path, "MB", quiet_);
    }
    line_->update(done / mb, total / mb);
    if (done >= total) line_->clear();
  });
}

CsvReadProgressLine::~CsvReadProgressLine() { set_csv_read_progress({}); }

}  // namespace gyrochain::cli
