// Progress of long work on stderr, drawn only when stderr is a terminal: the library reports
// (done, total) through a callback, the CLI draws it here and nowhere else.
#pragma once

#include <chrono>
#include <memory>
#include <string>

namespace gyrochain::cli {

/// One progress line ("tolerance: 45 % (450000 of 1000000 trials)") rewritten in place on a
/// terminal, at most five times a second, and cleared when done. Off when stderr is not a tty or
/// `quiet`; then it draws nothing at all.
class TerminalProgress {
 public:
  TerminalProgress(std::string label, std::string unit, bool quiet = false);
  ~TerminalProgress();
  TerminalProgress(const TerminalProgress&) = delete;
  TerminalProgress& operator=(const TerminalProgress&) = delete;
  /// Draw `done` of `total`.
  void update(long long done, long long total);
  /// Whether anything is drawn.
  bool on() const { return on_; }
  /// Clear the line if it is drawn (before another line is printed on stderr).
  void clear();

 private:
  std::string label_, unit_;
  bool on_, drawn_ = false;
  std::chrono::steady_clock::time_point last_{};
};

/// While it lives, every big CSV file the library reads (read_csv: a log for `allan`,
/// `calibrate --log`, `report --log`/`--allan-data`) draws "LABEL: reading FILE: 45 % (120 of
/// 266 MB)" on a terminal, as TerminalProgress does; files under 8 MB draw nothing.
class CsvReadProgressLine {
 public:
  explicit CsvReadProgressLine(std::string label, bool quiet = false);
  ~CsvReadProgressLine();
  CsvReadProgressLine(const CsvReadProgressLine&) = delete;
  CsvReadProgressLine& operator=(const CsvReadProgressLine&) = delete;

 private:
  std::string label_, path_;
  bool quiet_;
  std::unique_ptr<TerminalProgress> line_;
};

}  // namespace gyrochain::cli
