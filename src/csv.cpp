// Fast numeric CSV reader: one pass over the bytes, std::from_chars, no per-field allocation.
#include "gyrochain/csv.hpp"
#include "memory_hint.hpp"

#include <charconv>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "gyrochain/error.hpp"

#ifdef __linux__
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#endif

namespace gyrochain {

namespace {

const std::vector<double> no_numbers;
const std::vector<std::string> no_texts;


bool is_space(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') {
    s = s.substr(1, s.size() - 2);
    while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  }
  return s;
}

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

// The usual decimal number (sign, at most 19 digits with one point, an exponent), exact when the
// digits fit 2^53 and |exponent| <= 22: then m·10^e and m/10^e are one correctly rounded IEEE
// operation on exact operands (Clinger's fast path), the value std::from_chars returns. Anything
// else returns nullptr and is left to std::from_chars.
// Eight ASCII digits at p, as a number; is_eight_digits tests them first (SWAR, little-endian:
// the first character is the lowest byte; the constants are those of fast_float).
inline std::uint64_t load8(const char* p) {
  std::uint64_t v;
  std::memcpy(&v, p, 8);
  return v;
}
inline bool is_eight_digits(std::uint64_t v) {
  return ((v + 0x4646464646464646ull) | (v - 0x3030303030303030ull)) & 0x8080808080808080ull ? false : true;
}
inline std::uint64_t eight_digits(std::uint64_t v) {
  v -= 0x3030303030303030ull;
  v = v * 10 + (v >> 8);
  return (((v & 0x000000FF000000FFull) * 0x000F424000000064ull) +
          (((v >> 16) & 0x000000FF000000FFull) * 0x0000271000000001ull)) >> 32;
}
inline bool little_endian() {
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

// Decimal digits from q on, appended to m; q is left after them.
inline void take_digits(const char*& q, const char* end, std::uint64_t& m) {
  static const bool swar = little_endian();
  if (swar)
    while (end - q >= 8) {
      const std::uint64_t v = load8(q);
      if (!is_eight_digits(v)) break;
      m = m * 100000000u + eight_digits(v);  // wraps only past 19 digits, which are refused
      q += 8;
    }
  while (q != end && static_cast<unsigned>(*q - '0') < 10u) m = m * 10 + static_cast<unsigned>(*q++ - '0');
}

// The end of a field not parsed as a number: the first ',', '\n' or '\r' from q, or end.
inline const char* field_end(const char* q, const char* end) {
  static const bool swar = little_endian();
  if (swar)
    while (end - q >= 8) {
      const std::uint64_t v = load8(q);
      const auto zero_byte = [](std::uint64_t x) { return (x - 0x0101010101010101ull) & ~x & 0x8080808080808080ull; };
      const std::uint64_t hit = zero_byte(v ^ 0x2c2c2c2c2c2c2c2cull) | zero_byte(v ^ 0x0a0a0a0a0a0a0a0aull) |
                                zero_byte(v ^ 0x0d0d0d0d0d0d0d0dull);
      if (hit) return q + (__builtin_ctzll(hit) >> 3);  // the lowest flagged byte is exact
      q += 8;
    }
  while (q != end && *q != ',' && *q != '\n' && *q != '\r') ++q;
  return q;
}

const char* parse_plain_number(const char* p, const char* end, double& value) {
  static constexpr double pow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                     1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const char* q = p;
  const bool negative = q != end && *q == '-';
  if (negative) ++q;
  std::uint64_t m = 0;
  const char* const digits = q;
  take_digits(q, end, m);
  std::ptrdiff_t count = q - digits, fraction = 0;
  if (q != end && *q == '.') {
    const char* const f = ++q;
    take_digits(q, end, m);
    fraction = q - f;
    count += fraction;
  }
  if (count == 0 || count > 19 || m > (std::uint64_t{1} << 53)) return nullptr;
  long e = 0;
  if (q != end && (*q == 'e' || *q == 'E')) {
    ++q;
    bool eneg = false;
    if (q != end && (*q == '-' || *q == '+')) eneg = *q++ == '-';
    const char* const ed = q;
    while (q != end && static_cast<unsigned>(*q - '0') < 10u && q - ed < 6) e = e * 10 + (*q++ - '0');
    if (q == ed || (q != end && static_cast<unsigned>(*q - '0') < 10u)) return nullptr;
    if (eneg) e = -e;
  }
  e -= static_cast<long>(fraction);
  double v = static_cast<double>(m);
  if (e >= 0 && e <= 22) v *= pow10[e];
  else if (e < 0 && e >= -22) v /= pow10[-e];
  else if (m != 0) return nullptr;
  value = negative ? -v : v;
  return q;
}

[[noreturn]] void throw_nul(std::string_view text, const std::string& origin, std::size_t nul) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < nul; ++i) line += text[i] == '\n';
  throw InputError(origin + ": line " + std::to_string(line) + ": binary data (NUL byte), not a CSV text file");
}

CsvData parse_rows(std::string_view text, const std::string& origin, const std::vector<CsvColumnSpec>& columns);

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

CsvData parse_csv(std::string_view text, const std::string& origin,
                  const std::vector<CsvColumnSpec>& columns) {
  try {
    return parse_rows(text, origin, columns);
  } catch (const InputError&) {
    // A NUL byte anywhere is the error to report, even after a malformed row.
    if (const void* nul = std::memchr(text.data(), '\0', text.size()))
      throw_nul(text, origin, static_cast<std::size_t>(static_cast<const char*>(nul) - text.data()));
    throw;
  }
}

namespace {

// The reader proper. NUL bytes are looked for chunk by chunk just ahead of the rows (so the
// bytes are read from memory once, then parsed from cache); parse_csv reports a NUL found after
// an error.
CsvData parse_rows(std::string_view text, const std::string& origin, const std::vector<CsvColumnSpec>& columns) {
  CsvData out;
  out.origin = origin;
  for (const auto& c : columns) out.names.push_back(c.name);
  out.present.assign(columns.size(), false);
  out.numbers.resize(columns.size());
  out.texts.resize(columns.size());

  std::size_t checked = 0;  // text[0, checked) holds no NUL
  const auto check_to = [&](std::size_t upto) {
    upto = std::min(upto, text.size());
    if (upto <= checked) return;
    if (const void* nul = std::memchr(text.data() + checked, '\0', upto - checked))
      throw_nul(text, origin, static_cast<std::size_t>(static_cast<const char*>(nul) - text.data()));
    checked = upto;
  };
  constexpr std::size_t chunk = 128 * 1024;

  // Map from header position to request index (-1: not requested).
  std::vector<int> map;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  bool have_header = false;
  const char* const base = text.data();
  const std::size_t size = text.size();

  // Source lines of the rows: kept implicitly (first_line + row) while the rows are consecutive.
  const auto add_row = [&out](std::size_t line) {
    if (out.row_count == 0) {
      out.first_line = line;
    } else if (out.lines.empty() && line != out.first_line + out.row_count) {
      // The first gap (a comment or blank line among the rows): list the lines from here on.
      out.lines.reserve(out.row_count * 2 + 16);
      for (std::size_t i = 0; i < out.row_count; ++i) out.lines.push_back(out.first_line + i);
    }
    if (!out.lines.empty()) out.lines.push_back(line);
    ++out.row_count;
  };

  // The general reader of one data row (any spacing and quoting; every error message).
  const auto general_row = [&](std::string_view line) {
    const char* p = line.data();
    const char* const e = line.data() + line.size();
    std::size_t field_index = 0;
    while (true) {
      const char* fend = p;
      while (fend != e && *fend != ',') ++fend;
      const char* comma = fend != e ? fend : nullptr;
      if (field_index >= map.size())
        throw InputError(origin + ": line " + std::to_string(line_no) + ": more than the header's " +
                         std::to_string(map.size()) + " fields");
      const int r = map[field_index];
      if (r >= 0) {
        const std::string_view field = trim(std::string_view(p, static_cast<std::size_t>(fend - p)));
        const auto where = [&] {
          return origin + ": line " + std::to_string(line_no) + ", column " + std::to_string(field_index + 1) +
                 " (" + out.header[field_index] + ")";
        };
        if (columns[static_cast<std::size_t>(r)].text) {
          out.texts[static_cast<std::size_t>(r)].emplace_back(field);
        } else {
          if (field.empty()) throw InputError(where() + ": empty field, expected a number");
          const char* fb = field.data();
          const char* fe = field.data() + field.size();
          if (*fb == '+') ++fb;
          double v = 0.0;
          const auto res = std::from_chars(fb, fe, v);
          if (res.ec == std::errc::result_out_of_range)
            throw InputError(where() + ": \"" + excerpt(field) + "\" is out of the range of a double");
          if (res.ec != std::errc() || res.ptr != fe)
            throw InputError(where() + ": \"" + excerpt(field) + "\" is not a number");
          if (!std::isfinite(v)) {
            const std::string l = lower(field);
            throw InputError(where() + ": " + (l.find("nan") != std::string::npos ? "NaN" : "infinity") +
                             " is not allowed");
          }
          out.numbers[static_cast<std::size_t>(r)].push_back(v);
        }
      }
      ++field_index;
      if (!comma) break;
      p = comma + 1;
    }
    if (field_index != map.size())
      throw InputError(origin + ": line " + std::to_string(line_no) + ": " + std::to_string(field_index) +
                       " fields, the header has " + std::to_string(map.size()));
    add_row(line_no);
  };

  // The next line from pos, without its "\r\n" or "\n"; false for a blank or comment line.
  const auto take_line = [&](std::string_view& line) {
    const void* nl = std::memchr(base + pos, '\n', size - pos);
    const std::size_t end = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - base) : size;
    line = std::string_view(base + pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::size_t first = 0;
    while (first < line.size() && is_space(line[first])) ++first;
    return first != line.size() && line[first] != '#';
  };

  // Find the header row.
  while (pos < size && !have_header) {
    check_to(pos + chunk);
    std::string_view line;
    if (!take_line(line)) continue;

    have_header = true;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      const std::string_view field =
          trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
      const std::string name(field);
      for (const auto& h : out.header)
        if (h == name)
          throw InputError(origin + ": line " + std::to_string(line_no) + ": duplicate column \"" +
                           excerpt(name) + "\" in the header");
      out.header.push_back(name);
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    map.assign(out.header.size(), -1);
    for (std::size_t r = 0; r < columns.size(); ++r) {
      for (std::size_t h = 0; h < out.header.size(); ++h)
        if (out.header[h] == columns[r].name) {
          map[h] = static_cast<int>(r);
          out.present[r] = true;
        }
      if (!out.present[r] && columns[r].required) {
        std::string have;
        for (const auto& h : out.header) have += (have.empty() ? "" : ", ") + excerpt(h);
        throw InputError(origin + ": line " + std::to_string(line_no) + ": no column \"" +
                         columns[r].name + "\" in the header (columns: " + have + ")");
      }
    }
  }
  if (!have_header) throw InputError(origin + ": empty file (no header row)");
  pos = std::min(pos, size);

  // Reserve each column once, from the byte count: the rows are estimated from the newlines of the
  // first 64 KiB with a margin (reserved but untouched memory costs nothing), so the columns are
  // neither grown by doubling nor counted in an extra pass. Long columns get huge pages.
  {
    const std::size_t rest = size - pos;
    const std::size_t sample = std::min<std::size_t>(rest, 65536);
    const std::size_t sample_rows =
        static_cast<std::size_t>(std::count(base + pos, base + pos + sample, '\n')) + 1;
    const std::size_t guess =
        sample == rest ? sample_rows : rest / std::max<std::size_t>(1, sample / sample_rows) * 5 / 4 + 1024;
    for (std::size_t r = 0; r < columns.size(); ++r) {
      if (!out.present[r]) continue;
      if (columns[r].text) {
        out.texts[r].reserve(guess);
        detail::advise_huge_pages(out.texts[r].data(), guess * sizeof(std::string));
      } else {
        out.numbers[r].reserve(guess);
        detail::advise_huge_pages(out.numbers[r].data(), guess * sizeof(double));
      }
    }
  }

  // What each header position holds: 0 skip, 1 number, 2 text; and the request it fills.
  const std::size_t nf = map.size();
  std::vector<unsigned char> kind(nf, 0);
  for (std::size_t f = 0; f < nf; ++f)
    if (map[f] >= 0) kind[f] = columns[static_cast<std::size_t>(map[f])].text ? 2 : 1;
  std::vector<double> row_number(columns.size(), 0.0);
  std::vector<std::string_view> row_text(columns.size());
  const char* const end = base + size;

  while (pos < size) {
    if (pos + 4096 > checked) check_to(pos + chunk);
    // Fast path for the usual row: no comment, no spaces, quotes or '+' around numbers. Any
    // surprise leaves the row to the general reader, which accepts it or reports it.
    const char c0 = base[pos];
    if (c0 != ' ' && c0 != '\t' && c0 != '#' && c0 != '\r' && c0 != '\n') {
      const char* q = base + pos;
      bool ok = true;
      for (std::size_t f = 0; f < nf; ++f) {
        if (kind[f] == 1) {
          double v;
          if (const char* next = parse_plain_number(q, end, v)) {
            q = next;
          } else {
            const auto res = std::from_chars(q, end, v);
            if (res.ec != std::errc() || !std::isfinite(v)) {
              ok = false;
              break;
            }
            q = res.ptr;
          }
          row_number[static_cast<std::size_t>(map[f])] = v;
        } else {
          const char* s = q;
          q = field_end(q, end);
          if (kind[f] == 2) row_text[static_cast<std::size_t>(map[f])] = std::string_view(s, static_cast<std::size_t>(q - s));
        }
        if (f + 1 < nf) {
          if (q == end || *q != ',') {
            ok = false;
            break;
          }
          ++q;
        }
      }
      if (ok && q != end) {
        if (*q == '\r') ++q;
        if (q != end) {
          if (*q == '\n') ++q;
          else ok = false;
        }
      }
      if (ok) {
        ++line_no;
        for (std::size_t f = 0; f < nf; ++f) {
          if (kind[f] == 1) {
            const auto r = static_cast<std::size_t>(map[f]);
            out.numbers[r].push_back(row_number[r]);
          } else if (kind[f] == 2) {
            const auto r = static_cast<std::size_t>(map[f]);
            out.texts[r].emplace_back(trim(row_text[r]));
          }
        }
        add_row(line_no);
        pos = static_cast<std::size_t>(q - base);
        continue;
      }
    }

    std::string_view line;
    if (take_line(line)) general_row(line);
  }
  check_to(size);
  if (out.row_count == 0) throw InputError(origin + ": no data rows after the header");
  return out;
}

}  // namespace

std::string read_file_bytes(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a file");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw InputError(path + ": cannot be read");
  std::string data;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > 0) data.resize(static_cast<std::size_t>(size));
  std::size_t got = data.empty() ? 0 : std::fread(data.data(), 1, data.size(), f.get());
  data.resize(got);
  // Files whose size is not known in advance (pipes, /proc) are read in chunks.
  char buf[65536];
  while (true) {
    const std::size_t n = std::fread(buf, 1, sizeof buf, f.get());
    if (n == 0) break;
    data.append(buf, n);
  }
  if (std::ferror(f.get())) throw InputError(path + ": read error");
  return data;
}

CsvData read_csv(const std::string& path, const std::vector<CsvColumnSpec>& columns) {
#ifdef __linux__
  // A regular file is mapped and prefaulted in one call: no copy, and no page-by-page faults
  // (which dominate the cost of reading a large file into a fresh buffer on virtual machines).
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    struct stat st {};
    if (fd >= 0 && ::fstat(fd, &st) == 0 && st.st_size > 0) {
      const auto size = static_cast<std::size_t>(st.st_size);
      void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      ::close(fd);
      if (p != MAP_FAILED) {
        struct Unmap {
          void* p;
          std::size_t n;
          ~Unmap() { ::munmap(p, n); }
        } guard{p, size};
        return parse_csv(std::string_view(static_cast<const char*>(p), size), path, columns);
      }
    } else if (fd >= 0) {
      ::close(fd);
    }
  }
#endif
  const std::string text = read_file_bytes(path);
  return parse_csv(text, path, columns);
}

}  // namespace gyrochain
