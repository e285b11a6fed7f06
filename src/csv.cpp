// Numeric CSV reader: pieces of whole lines, a fast path for rows of plain numbers, RFC 4180 quoting,
// parse_double, errors naming the line and column.
#include "csv.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>

#include "gyrochain/error.hpp"
#include "edit_distance.hpp"
#include "huge_pages.hpp"
#include "parse_double.hpp"

namespace gyrochain {

namespace {

const std::vector<double> no_numbers;
const std::vector<std::string> no_texts;
const std::vector<std::int64_t> no_stamps;

bool is_space(char c) { return c == ' ' || c == '\t'; }

std::string_view trim_spaces(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// One field of a row by RFC 4180: a field whose first non-space character is a double quote
// runs to the matching quote, may hold commas, and has each doubled quote ("") read as one.
// Spaces outside the quotes are ignored.
struct Field {
  std::string_view text;  // without the quotes; points into the line or into the scratch string
  bool quoted = false;
};

// Reads the fields of one line in turn. `where(index)` names the line and column of field
// `index` (0-based) for the messages.
class FieldCursor {
 public:
  FieldCursor(std::string_view line, char delim) : line_(line), delim_(delim) {}

  // The next field into `f`; false once the line is used up.
  template <class Where>
  bool next(Field& f, const Where& where) {
    if (done_) return false;
    std::size_t p = pos_;
    while (p < line_.size() && blank(line_[p])) ++p;
    if (p < line_.size() && line_[p] == '"') {
      read_quoted(p + 1, f, where);
    } else {
      const std::size_t comma = line_.find(delim_, p);
      f.text = trim_spaces(line_.substr(p, comma == std::string_view::npos ? std::string_view::npos : comma - p));
      f.quoted = false;
      finish_at(comma);
    }
    ++index_;
    return true;
  }

 private:
  template <class Where>
  void read_quoted(std::size_t p, Field& f, const Where& where) {
    scratch_.clear();
    bool doubled = false;
    std::size_t start = p;
    while (true) {
      const std::size_t q = line_.find('"', p);
      if (q == std::string_view::npos)
        throw InputError(where(index_), "unterminated quoted field (a quoted field must end on its line)");
      if (q + 1 < line_.size() && line_[q + 1] == '"') {  // "" inside quotes: one quote
        scratch_.append(line_.substr(start, q + 1 - start));
        doubled = true;
        p = start = q + 2;
        continue;
      }
      if (doubled) {
        scratch_.append(line_.substr(start, q - start));
        f.text = scratch_;
      } else {
        f.text = line_.substr(start, q - start);
      }
      p = q + 1;
      break;
    }
    while (p < line_.size() && blank(line_[p])) ++p;
    if (p < line_.size() && line_[p] != delim_)
      throw InputError(where(index_), "text after the closing quote of a quoted field");
    f.quoted = true;
    finish_at(p < line_.size() ? p : std::string_view::npos);
  }

  void finish_at(std::size_t comma) {
    if (comma == std::string_view::npos) done_ = true;
    else pos_ = comma + 1;
  }

  // A space around a field; a tab too, unless it separates the fields.
  bool blank(char c) const { return c == ' ' || (c == '\t' && delim_ != '\t'); }

  std::string_view line_;
  char delim_;
  std::string scratch_;
  std::size_t pos_ = 0, index_ = 0;
  bool done_ = false;
};

// Printable excerpt of a bad field for a one-line message.
std::string excerpt(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 40)) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  if (s.size() > 40) out += "...";
  return out;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// The 1-based line of the first NUL byte of `text`, whose first line is `first_line`; 0: none.
std::size_t nul_line(std::string_view text, std::size_t first_line) {
  const void* nul = std::memchr(text.data(), '\0', text.size());
  if (!nul) return 0;
  const auto at = static_cast<std::size_t>(static_cast<const char*>(nul) - text.data());
  return first_line + static_cast<std::size_t>(std::count(text.data(), text.data() + at, '\n'));
}

// The location of line `line_no` of `origin` (1-based), and of its column `index` (0-based) and
// that column's header name (empty: none): what every message of the reader names.
Location at_line(const std::string& origin, std::size_t line_no) {
  return Location{.file = origin, .line = static_cast<long>(line_no)};
}
Location at_column(const std::string& origin, std::size_t line_no, std::size_t index, const std::string& name = {}) {
  return Location{.file = origin, .line = static_cast<long>(line_no), .column = static_cast<long>(index + 1),
                  .column_name = name};
}

[[noreturn]] void throw_binary(const std::string& origin, std::size_t line) {
  throw InputError(at_line(origin, line), "binary data (NUL byte), not a CSV text file");
}

// UTF-16 text (a byte-order mark FF FE or FE FF, or ASCII with every other byte NUL, as some
// Windows tools save "Unicode" text): named with the fix, not read as binary junk.
void refuse_utf16(std::string_view start, const std::string& origin) {
  const bool bom = start.substr(0, 2) == "\xFF\xFE" || start.substr(0, 2) == "\xFE\xFF";
  bool pattern = start.size() >= 4;
  for (std::size_t i = 0; pattern && i + 1 < std::min<std::size_t>(start.size(), 64); i += 2)
    pattern = (start[i] == '\0') != (start[i + 1] == '\0');
  if (bom || pattern)
    throw InputError(Location{.file = origin}, "UTF-16 text" + std::string(bom ? " (with a byte-order mark)" : "") +
                     ", not UTF-8: save it as UTF-8 (or convert it: iconv -f UTF-16 -t UTF-8 FILE > FILE8)");
}

// The header name nearest to a wanted one: one equal but for case, else the closest within an
// edit distance of a third of the wanted name's length (rounded down); nullptr when none is that near.
const std::string* nearest_name(const std::string& wanted, const std::vector<std::string>& header) {
  const std::string* best = nullptr;
  std::size_t best_d = wanted.size() / 3 + 1;
  for (const auto& h : header) {
    const std::size_t d = detail::edit_distance(wanted, h);
    if (d < best_d) {  // a name equal but for case has distance 0
      best = &h;
      best_d = d;
    }
  }
  return best;
}

// The header row: every name, and for each header position the request it fills (-1: none).
std::vector<int> read_header(std::string_view line, std::size_t line_no, char delim,
                             const std::vector<CsvColumnSpec>& columns, CsvData& out) {
  const std::string& origin = out.origin;
  const Location line_at = at_line(origin, line_no);
  const auto where = [&](std::size_t i) { return at_column(origin, line_no, i); };
  FieldCursor cursor(line, delim);
  for (Field f; cursor.next(f, where);) {
    const std::string name(trim_spaces(f.text));
    for (const auto& h : out.header)
      if (h == name) throw InputError(line_at, "duplicate column \"" + excerpt(name) + "\" in the header");
    out.header.push_back(name);
  }
  std::vector<int> map(out.header.size(), -1);
  for (std::size_t r = 0; r < columns.size(); ++r) {
    for (std::size_t h = 0; h < out.header.size(); ++h)
      if (out.header[h] == columns[r].name) {
        map[h] = static_cast<int>(r);
        out.present[r] = true;
      }
    if (!out.present[r] && columns[r].required) {
      const std::string missing = "no column \"" + columns[r].name + "\" in the header";
      if (const std::string* near = nearest_name(columns[r].name, out.header))
        throw InputError(line_at, missing + " (did you mean \"" + excerpt(*near) + "\"?)");
      std::string have;
      for (const auto& h : out.header) have += (have.empty() ? "" : ", ") + excerpt(h);
      throw InputError(line_at, missing + " (columns: " + have + ")");
    }
  }
  return map;
}

// A numeric field; `where` names its line and column for the messages.
template <class Where>
double parse_number(std::string_view field, double max_abs, const Where& where) {
  if (field.empty()) throw InputError(where(), "empty field, expected a number");
  const char* begin = field.data();
  const char* const end = field.data() + field.size();
  if (*begin == '+') ++begin;  // from_chars takes no '+'; a file may well have one
  if (begin != end && (*begin == '+' || *begin == '-') && begin != field.data())
    throw InputError(where(), "\"" + excerpt(field) + "\" is not a number (two signs)");
  double v = 0.0;
  const auto res = parse_double(begin, end, v);
  if (res.ec == std::errc::result_out_of_range)
    throw InputError(where(), "\"" + excerpt(field) + "\" is out of the range of a double");
  if (res.ec != std::errc() || res.ptr != end) {
    if (field.find(',') != std::string_view::npos)
      throw InputError(where(), "\"" + excerpt(field) +
                       "\" is not a number: a decimal comma (or a thousands separator) is not read; write 1.875");
    throw InputError(where(), "\"" + excerpt(field) + "\" is not a number");
  }
  if (!std::isfinite(v))
    throw InputError(where(), std::string(lower(field).find("nan") != std::string::npos ? "NaN" : "infinity") +
                                          " is not allowed");
  if (std::abs(v) > max_abs) {
    char limit[32];
    std::snprintf(limit, sizeof limit, "%g", max_abs);
    std::string text = limit;
    if (const auto plus = text.find("e+"); plus != std::string::npos) text.erase(plus + 1, 1);  // 1e15
    throw InputError(where(), "\"" + excerpt(field) + "\" is beyond the " + text +
                     " a measured value may reach (is the column's unit right?)");
  }
  return v;
}

// A time stamp field (CsvColumnSpec::ns_stamp): a whole number of ns >= 0, or nullopt.
std::optional<std::int64_t> stamp_of(std::string_view field) {
  std::int64_t t = 0;
  const auto r = std::from_chars(field.data(), field.data() + field.size(), t);
  if (r.ec != std::errc() || r.ptr != field.data() + field.size() || t < 0) return std::nullopt;
  return t;
}

void count_row(std::size_t line_no, CsvData& out);

// One data row: its requested fields appended to their columns.
void read_row(std::string_view line, std::size_t line_no, char delim, const std::vector<int>& map,
              const std::vector<CsvColumnSpec>& columns, CsvData& out) {
  const std::string& origin = out.origin;
  const auto where = [&](std::size_t i) {
    return at_column(origin, line_no, i, i < out.header.size() ? out.header[i] : std::string());
  };
  std::size_t field_index = 0;
  FieldCursor cursor(line, delim);
  for (Field f; cursor.next(f, where); ++field_index) {
    if (field_index >= map.size())
      throw InputError(at_line(origin, line_no), "more than the header's " +
                       std::to_string(map.size()) + " fields");
    if (const int r = map[field_index]; r >= 0) {
      const auto req = static_cast<std::size_t>(r);
      if (columns[req].text) {
        out.texts[req].emplace_back(f.text);
      } else if (columns[req].ns_stamp) {
        const std::string_view field = f.quoted ? trim_spaces(f.text) : f.text;
        const std::optional<std::int64_t> t = stamp_of(field);
        if (!t)
          throw InputError(where(field_index),
                           "\"" + excerpt(field) + "\" is not a time stamp (a whole number of ns, >= 0)");
        out.stamps[req].push_back(*t);
      } else {
        const std::string_view field = f.quoted ? trim_spaces(f.text) : f.text;
        out.numbers[req].push_back(parse_number(field, columns[req].max_abs, [&] { return where(field_index); }));
      }
    }
  }
  if (field_index != map.size())
    throw InputError(at_line(origin, line_no), std::to_string(field_index) +
                     " fields, the header has " + std::to_string(map.size()));
  count_row(line_no, out);
}

// The fast path of a data row: a row of unquoted fields whose numbers parse_double reads whole,
// finite and within their column's max_abs, read in one pass from `p` into `values` and `texts`
// (per request), with no line found first and no string built. Returns the end of the row (its
// '\r', '\n' or `end`), or nullptr for any other row (a blank or comment line, quotes, a bad or
// missing field), which read_row then reads, refusing it with its message where it is bad. It
// calls parse_double on the same characters as parse_number, so a number is bit for bit the same
// on either path.
const char* fast_row(const char* p, const char* end, char delim, const std::vector<int>& map,
                     const std::vector<CsvColumnSpec>& columns, std::vector<double>& values,
                     std::vector<std::string_view>& texts, std::vector<std::int64_t>& stamps) {
  const auto blank = [delim](char c) { return c == ' ' || (c == '\t' && delim != '\t'); };
  const auto line_end = [end](const char* q) { return q == end || *q == '\n' || *q == '\r'; };
  const std::size_t fields = map.size();
  for (std::size_t i = 0; i < fields; ++i) {
    while (p != end && blank(*p)) ++p;
    const int r = map[i];
    if (r >= 0 && columns[static_cast<std::size_t>(r)].ns_stamp) {
      std::int64_t t = 0;
      const auto res = std::from_chars(p, end, t);  // no '+' taken, as stamp_of
      if (res.ec != std::errc() || t < 0) return nullptr;
      p = res.ptr;
      while (p != end && blank(*p)) ++p;
      stamps[static_cast<std::size_t>(r)] = t;
    } else if (r >= 0 && !columns[static_cast<std::size_t>(r)].text) {
      if (p != end && *p == '+') {
        ++p;
        if (p != end && (*p == '+' || *p == '-')) return nullptr;
      }
      double v = 0.0;
      const auto res = parse_double(p, end, v);
      if (res.ec != std::errc() || !std::isfinite(v) || std::abs(v) > columns[static_cast<std::size_t>(r)].max_abs)
        return nullptr;
      p = res.ptr;
      while (p != end && blank(*p)) ++p;
      values[static_cast<std::size_t>(r)] = v;
    } else {
      const char* const start = p;
      while (p != end && *p != delim && *p != '\n' && *p != '\r' && *p != '"') ++p;
      if (p != end && *p == '"') return nullptr;
      if (r >= 0) texts[static_cast<std::size_t>(r)] = trim_spaces(std::string_view(start, static_cast<std::size_t>(p - start)));
    }
    if (i + 1 < fields) {
      if (p == end || *p != delim) return nullptr;
      ++p;
    } else if (!line_end(p)) {
      return nullptr;
    }
  }
  return p;
}

// A data row read at line `line_no`: counted, and its line listed once the rows stop being
// consecutive lines.
void count_row(std::size_t line_no, CsvData& out) {
  if (out.row_count == 0) {
    out.first_line = line_no;
  } else if (out.lines.empty() && line_no != out.first_line + out.row_count) {
    // The first gap (a comment or blank line among the rows): list the lines from here on.
    for (std::size_t i = 0; i < out.row_count; ++i) out.lines.push_back(out.first_line + i);
  }
  if (!out.lines.empty()) out.lines.push_back(line_no);
  ++out.row_count;
}

// The reader proper, fed whole lines piece by piece (a piece may end without a line end only at
// the end of the text): the header first, then the rows.
class CsvParser {
 public:
  // fast: rows of plain numbers take fast_row (false: every row read_row, for the tests).
  CsvParser(const std::string& origin, const std::vector<CsvColumnSpec>& columns, bool fast = true)
      : columns_(columns), fast_(fast) {
    out_.origin = origin;
    for (const auto& c : columns) out_.names.push_back(c.name);
    out_.present.assign(columns.size(), false);
    out_.numbers.resize(columns.size());
    out_.texts.resize(columns.size());
    out_.stamps.resize(columns.size());
  }

  // Parse the lines of `text`, the next piece of whole lines (only the text's last piece may end
  // without a line end), after checking it holds no NUL byte.
  void feed(std::string_view text) {
    if (at_start_ && !text.empty()) refuse_utf16(text, out_.origin);
    if (const std::size_t nul = nul_line(text, line_no_ + 1)) throw_binary(out_.origin, nul);
    if (at_start_ && !text.empty()) {
      // A UTF-8 byte-order mark, which spreadsheets write, is not part of the first name.
      if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
      at_start_ = false;
    }
    const char* p = text.data();
    const char* const end = p + text.size();
    std::vector<double> values(columns_.size());
    std::vector<std::string_view> texts(columns_.size());
    std::vector<std::int64_t> stamps(columns_.size());
    while (p < end) {
      ++line_no_;
      const char* e = have_header_ && fast_ ? fast_row(p, end, delim_, map_, columns_, values, texts, stamps) : nullptr;
      if (e) {
        for (std::size_t r = 0; r < columns_.size(); ++r) {
          if (!out_.present[r]) continue;
          if (columns_[r].text) out_.texts[r].emplace_back(texts[r]);
          else if (columns_[r].ns_stamp) out_.stamps[r].push_back(stamps[r]);
          else out_.numbers[r].push_back(values[r]);
        }
        count_row(line_no_, out_);
      } else {
        // LF, CRLF and a lone CR (old Mac files, some loggers) each end a line.
        e = p;
        while (e != end && *e != '\n' && *e != '\r') ++e;
        const std::string_view line(p, static_cast<std::size_t>(e - p));
        const std::string_view content = trim_spaces(line);
        if (!content.empty() && (content.front() != '#' || (!have_header_ && names_hash_column(content)))) {  // else blank or comment
          if (have_header_) {
            read_row(line, line_no_, delim_, map_, columns_, out_);
          } else {
            delim_ = delimiter_of(line, line_no_);
            map_ = read_header(line, line_no_, delim_, columns_, out_);
            have_header_ = true;
            reserve_rows(text, static_cast<std::size_t>(e - text.data()));
          }
        }
      }
      p = e;
      if (p != end) {
        if (*p == '\r' && p + 1 != end && p[1] == '\n') ++p;
        ++p;
      }
    }
  }

  // Lines fed so far.
  std::size_t lines() const { return line_no_; }

  // The size of the whole text, when it is fed in pieces (for reserve_rows).
  void expect_bytes(std::size_t n) { expected_bytes_ = n; }

  CsvData finish() {
    if (!have_header_) throw InputError(Location{.file = out_.origin}, "empty file (no header row)");
    if (out_.row_count == 0) throw InputError(Location{.file = out_.origin}, "no data rows after the header");
    return std::move(out_);
  }

 private:
  const std::vector<CsvColumnSpec>& columns_;
  bool fast_ = true;
  CsvData out_;
  // The header's field separator: ',' (RFC 4180), or a tab when the header has tabs and no comma
  // (a spreadsheet's "text" export, read as it is). A ';' header is refused: its numbers are
  // written with decimal commas, and guessing them is how a wrong answer starts.
  char delimiter_of(std::string_view header, std::size_t line_no) const {
    if (header.find(',') != std::string_view::npos) return ',';
    if (header.find('\t') != std::string_view::npos && trim_spaces(header).find('\t') != std::string_view::npos)
      return '\t';
    if (header.find(';') != std::string_view::npos)
      throw InputError(at_line(out_.origin, line_no),
                       "fields separated by ';' (a spreadsheet's export in a decimal-comma locale): export it "
                       "with ',' between fields and '.' in numbers, or convert it, e.g. tr ';,' ',.'");
    return ',';
  }

  // Room in the numeric columns for the rows of a file of expected_bytes_ (set by read_csv; else
  // the text's own size), estimated from the line ends in up to 64 KiB of `text` after the header
  // (a tenth more, so a steady record grows its arrays once at most).
  void reserve_rows(std::string_view text, std::size_t header_end) {
    const std::size_t rest = text.size() - header_end;
    const std::size_t sample = std::min<std::size_t>(std::size_t{1} << 16, rest);
    if (sample == 0) return;
    const std::size_t total = std::max(rest, expected_bytes_ > header_end ? expected_bytes_ - header_end : 0);
    const auto ends = static_cast<std::size_t>(std::count(text.data() + header_end, text.data() + header_end + sample, '\n'));
    const double rows = static_cast<double>(ends + 1) * static_cast<double>(total) / static_cast<double>(sample);
    const auto n = static_cast<std::size_t>(1.1 * rows) + 16;
    for (std::size_t r = 0; r < columns_.size(); ++r)
      if (out_.present[r] && columns_[r].ns_stamp) {
        out_.stamps[r].reserve(n);
        detail::advise_huge_pages(out_.stamps[r].data(), n * sizeof(std::int64_t));
      } else if (out_.present[r] && !columns_[r].text) {
        out_.numbers[r].reserve(n);
        detail::advise_huge_pages(out_.numbers[r].data(), n * sizeof(double));
      }
  }

  // Before the header: whether a '#' line's first name is a requested column's (EuRoC's
  // "#timestamp [ns]"), so that the line is the header rather than a comment.
  bool names_hash_column(std::string_view line) const {
    const std::string_view first = trim_spaces(line.substr(0, line.find_first_of(",\t")));
    return std::any_of(columns_.begin(), columns_.end(), [&](const CsvColumnSpec& c) { return c.name == first; });
  }

  std::vector<int> map_;
  char delim_ = ',';
  bool have_header_ = false;
  bool at_start_ = true;
  std::size_t expected_bytes_ = 0;
  std::size_t line_no_ = 0;
};

}  // namespace

std::size_t CsvData::index(std::string_view name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return i;
  return static_cast<std::size_t>(-1);
}

bool CsvData::has(std::string_view name) const {
  const std::size_t i = index(name);
  return i < names.size() && present[i];
}

const std::vector<double>& CsvData::column(std::string_view name) const {
  const std::size_t i = index(name);
  return i < names.size() ? numbers[i] : no_numbers;
}

const std::vector<std::string>& CsvData::text_column(std::string_view name) const {
  const std::size_t i = index(name);
  return i < names.size() ? texts[i] : no_texts;
}

const std::vector<std::int64_t>& CsvData::stamp_column(std::string_view name) const {
  const std::size_t i = index(name);
  return i < names.size() ? stamps[i] : no_stamps;
}

Location CsvData::at(std::size_t row, const std::string& name) const {
  Location l = at_column(origin, line(row), 0, name);
  const auto h = std::find(header.begin(), header.end(), name);
  l.column = h == header.end() ? 0 : static_cast<long>(h - header.begin()) + 1;
  return l;
}

CsvData parse_csv(std::string_view text, const std::string& origin, const std::vector<CsvColumnSpec>& columns) {
  CsvParser parser(origin, columns);
  parser.feed(text);
  return parser.finish();
}

CsvData detail::parse_csv_general(std::string_view text, const std::string& origin,
                                  const std::vector<CsvColumnSpec>& columns) {
  CsvParser parser(origin, columns, false);
  parser.feed(text);
  return parser.finish();
}

namespace {
CsvReadProgress& read_progress() {
  static CsvReadProgress p;
  return p;
}
}  // namespace

void set_csv_read_progress(CsvReadProgress progress) { read_progress() = std::move(progress); }

CsvData read_csv(const std::string& path, const std::vector<CsvColumnSpec>& columns) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(Location{.file = path}, "no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(Location{.file = path}, "is a directory, not a file");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw InputError(Location{.file = path}, "cannot be read");
  const CsvReadProgress& progress = read_progress();
  const auto size = std::filesystem::file_size(path, ec);
  const long long total = ec ? 0 : static_cast<long long>(size);
  long long done = 0;
  // One reused buffer: the whole lines read so far are parsed, the partial last line moves to
  // the front for the next read (the buffer grows only for a line longer than itself).
  std::string buf(std::size_t{1} << 20, '\0');
  std::size_t held = 0, piece_line = 1;
  const auto read_more = [&] {
    if (held == buf.size()) buf.resize(2 * buf.size());
    const std::size_t n = std::fread(buf.data() + held, 1, buf.size() - held, f.get());
    if (std::ferror(f.get())) throw InputError(Location{.file = path}, "read error");
    held += n;
    done += static_cast<long long>(n);
    if (progress && total > 0) progress(path, std::min(done, total), total);
    return n > 0;
  };
  CsvParser parser(path, columns);
  parser.expect_bytes(static_cast<std::size_t>(total));
  // UTF-16 is named before the search for NUL bytes below, which would call it binary.
  bool more = read_more();
  if (held > 0) refuse_utf16(std::string_view(buf.data(), held), path);
  try {
    for (bool first = true; more; first = false) {
      if (!first) more = read_more();
      const std::size_t last_nl = std::string_view(buf.data(), held).rfind('\n');
      const std::size_t whole = !more ? held : last_nl == std::string_view::npos ? 0 : last_nl + 1;
      piece_line = parser.lines() + 1;
      parser.feed(std::string_view(buf.data(), whole));
      std::memmove(buf.data(), buf.data() + whole, held - whole);
      held -= whole;
    }
  } catch (const InputError&) {
    // A NUL byte further on is the error to report, even after a malformed row. The piece being
    // parsed had none, so the first one in it or after it is the file's first.
    for (bool rest_more = true; rest_more; rest_more = (held = 0, read_more())) {
      const std::string_view rest(buf.data(), held);
      if (const std::size_t nul = nul_line(rest, piece_line)) throw_binary(path, nul);
      piece_line += static_cast<std::size_t>(std::count(rest.begin(), rest.end(), '\n'));
    }
    throw;
  }
  return parser.finish();
}

}  // namespace gyrochain
