// Internal: reader of numeric CSV files with a header row (rate-table readings, sample records).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "gyrochain/error.hpp"

namespace gyrochain {

/// The largest magnitude of a measured value (a voltage, rate, code, temperature or time): far
/// beyond any the tool reads, so 1e300 (a unit or export error) is refused with its line and
/// column rather than overflowing the sums of a fit. The readers of readings, logs and records
/// set it as their columns' max_abs.
inline constexpr double csv_max_abs = 1e15;

/// One column a caller wants from a CSV file.
struct CsvColumnSpec {
  std::string name;       ///< header name (matched after trimming spaces and quotes)
  bool required = true;   ///< a missing required column is an InputError
  bool text = false;      ///< keep the field as text (e.g. a group label) instead of a number
  /// A number of larger magnitude is an error naming its line and column (csv_max_abs for
  /// measured values); infinity: any finite number.
  double max_abs = std::numeric_limits<double>::infinity();
  /// The field is a time stamp, a whole number of ns >= 0, parsed as the row is read and kept as
  /// an int64 (CsvData::stamps): 8 bytes a row where its text took a string's 32 and more. A
  /// field that is not one is refused at its line and column ("is not a time stamp").
  bool ns_stamp = false;
};

/// The requested columns of a CSV file. Columns not requested are counted but not parsed.
struct CsvData {
  std::string origin;                          ///< file name (or label) used in messages
  std::vector<std::string> header;             ///< every header name, in file order
  std::vector<std::string> names;              ///< the requested names, in request order
  std::vector<bool> present;                   ///< per request: found in the header
  std::vector<std::vector<double>> numbers;    ///< per request: values (empty if text or absent)
  std::vector<std::vector<std::string>> texts; ///< per request: fields (empty unless text)
  std::vector<std::vector<std::int64_t>> stamps; ///< per request: time stamps (ns; empty unless ns_stamp)
  std::size_t row_count = 0;                   ///< number of data rows
  std::size_t first_line = 0;                  ///< 1-based source line of the first data row
  /// 1-based source line of each data row; left empty while the rows are consecutive lines from
  /// first_line (no comment or blank line among them), so a long record needs no such array.
  std::vector<std::size_t> lines;

  /// Number of data rows.
  std::size_t rows() const { return row_count; }
  /// 1-based source line of data row `row` (row < rows()).
  std::size_t line(std::size_t row) const { return lines.empty() ? first_line + row : lines[row]; }
  /// Index of a requested column in `names`, or npos.
  std::size_t index(std::string_view name) const;
  /// True if the requested column was found in the header.
  bool has(std::string_view name) const;
  /// Values of a requested numeric column (empty if absent).
  const std::vector<double>& column(std::string_view name) const;
  /// Fields of a requested text column (empty if absent).
  const std::vector<std::string>& text_column(std::string_view name) const;
  /// Time stamps (ns) of a requested ns_stamp column (empty if absent).
  const std::vector<std::int64_t>& stamp_column(std::string_view name) const;
  /// Where data row `row`'s field of the header column `name` lies, for a reader's message:
  /// the origin, the row's line, the column's 1-based place in the header and its name
  /// (text() "FILE: line L, column C (name)"; column 0 when the header has no such name).
  Location at(std::size_t row, const std::string& name) const;
};

/// Parse CSV text: a UTF-8 byte-order mark at the start is skipped; the first row that is neither
/// blank nor a `#` comment is the header (a `#` line whose first name is a requested column's,
/// as EuRoC's "#timestamp [ns]", is the header, its name keeping the `#`); blank lines and lines starting with `#` are skipped
/// everywhere; LF, CRLF and a lone CR end lines; spaces and tabs around fields are ignored.
/// Fields are separated by ',' or, when the header has tabs and no comma, by tabs; a header
/// separated by ';' (decimal-comma locales) and UTF-16 text are refused with the fix. A number
/// with two signs ("+-60"), or beyond its column's max_abs, is refused. Quoting is
/// RFC 4180's within a line: a field in double quotes may hold commas and doubled quotes ("" for
/// one), a quoted number is the number inside the quotes, a quoted text keeps its inner spaces.
/// Numeric fields are parsed with parse_double in C locale; NaN and infinity are rejected, and a
/// decimal comma ("1,875") is an error that says so. A missing required column names the header
/// name nearest to it (equal but for case, or within an edit distance of a third of its length).
/// @param text the file contents
/// @param origin name used in messages ("file")
/// @throws InputError "origin: line L, column C (name): what is wrong" for a malformed row, a
///         missing required column, a duplicate header, an unterminated quote, NUL bytes, an empty
///         file or no data rows.
CsvData parse_csv(std::string_view text, const std::string& origin,
                  const std::vector<CsvColumnSpec>& columns);

namespace detail {
/// parse_csv with every row read by the general path (its fields found one by one, each
/// number's field cut out before parse_double reads it), never the fast path that parse_csv
/// takes on rows of plain numbers: the reference the tests hold the fast path to, bit for bit.
CsvData parse_csv_general(std::string_view text, const std::string& origin,
                          const std::vector<CsvColumnSpec>& columns);
}  // namespace detail

/// Progress of read_csv: the file, the bytes read so far and its size, after each piece.
using CsvReadProgress = std::function<void(const std::string& path, long long done, long long total)>;

/// Install the progress callback of every later read_csv (empty: none, the default). A front end
/// sets it once, before it reads, to show a big log's progress on a terminal; the callback may
/// throw to stop the read.
void set_csv_read_progress(CsvReadProgress progress);

/// Read a file as parse_csv reads its text, in pieces of 1 MiB (the file is never held whole:
/// one reused buffer, which first-touch page faults make cheaper than a buffer of the file's
/// size), reporting each piece to the set_csv_read_progress callback.
/// @throws InputError "path: no such file" / "is a directory, not a file" / "cannot be read" /
///         "read error", or as parse_csv.
CsvData read_csv(const std::string& path, const std::vector<CsvColumnSpec>& columns);

}  // namespace gyrochain
