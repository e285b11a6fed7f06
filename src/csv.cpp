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
  CsvData out;
  out.origin = origin;
  for (const auto& c : columns) out.names.push_back(c.name);
  out.present.assign(columns.size(), false);
  out.numbers.resize(columns.size());
  out.texts.resize(columns.size());

  if (std::memchr(text.data(), '\0', text.size()) != nullptr) {
    std::size_t line = 1;
    const std::size_t nul = static_cast<std::size_t>(
        static_cast<const char*>(std::memchr(text.data(), '\0', text.size())) - text.data());
    for (std::size_t i = 0; i < nul; ++i) line += text[i] == '\n';
    throw InputError(origin + ": line " + std::to_string(line) +
                     ": binary data (NUL byte), not a CSV text file");
  }

  // Map from header position to request index (-1: not requested).
  std::vector<int> map;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  bool have_header = false;
  const char* const base = text.data();
  const std::size_t size = text.size();
  while (pos < size) {
    const void* nl = std::memchr(base + pos, '\n', size - pos);
    const std::size_t end = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - base) : size;
    std::string_view line(base + pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::size_t first = 0;
    while (first < line.size() && is_space(line[first])) ++first;
    if (first == line.size() || line[first] == '#') continue;

    if (!have_header) {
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
      // An upper bound on the rows (the remaining newlines, counted at memchr speed), to
      // reserve each column once.
      std::size_t guess = 1;
      for (const char* q = base + std::min(pos, size); q < base + size;) {
        const void* hit = std::memchr(q, '\n', static_cast<std::size_t>(base + size - q));
        if (!hit) break;
        ++guess;
        q = static_cast<const char*>(hit) + 1;
      }
      for (std::size_t r = 0; r < columns.size(); ++r) {
        if (!out.present[r]) continue;
        if (columns[r].text) {
          out.texts[r].reserve(guess);
        } else {
          out.numbers[r].reserve(guess);
          detail::advise_huge_pages(out.numbers[r].data(), guess * sizeof(double));
        }
      }
      out.lines.reserve(guess);
      continue;
    }

    // A data row.
    const char* p = line.data();
    const char* const e = line.data() + line.size();
    std::size_t field_index = 0;
    while (true) {
      // Fields are short: a plain scan beats a memchr call per field.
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
    out.lines.push_back(line_no);
  }
  if (!have_header) throw InputError(origin + ": empty file (no header row)");
  if (out.lines.empty()) throw InputError(origin + ": no data rows after the header");
  return out;
}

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
