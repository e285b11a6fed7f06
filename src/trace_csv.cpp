// The trace CSV writer: shortest round-trip numbers, streamed in pieces from one buffer.
#include "gyrochain/trace_csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>

#include "numfmt.hpp"

namespace gyrochain {

namespace {

// Shortest text of a column value, remembered: rates repeat from row to row (plateaus, holds),
// so most rate fields are a copy of the previous row's text.
class CachedNumber {
 public:
  char* write(char* out, double v) {
    if (len_ == 0 || std::memcmp(&v, &last_, sizeof v) != 0) {
      last_ = v;
      len_ = static_cast<std::size_t>(write_shortest(text_, v) - text_);
    }
    std::memcpy(out, text_, sizeof text_);  // fixed size: inlined; the row buffer has the room
    return out + len_;
  }
  bool same(double v) const { return len_ != 0 && std::memcmp(&v, &last_, sizeof v) == 0; }
  const char* text() const { return text_; }
  std::size_t size() const { return len_; }

 private:
  double last_ = 0.0;
  std::size_t len_ = 0;
  char text_[shortest_max_chars];
};

// The time column t = k/fs, when fs is an integer dividing 10^D (D <= 9): t is the double nearest
// the decimal N/10^D with N = k 10^D/fs, and while the spacing of doubles near t is below 10^-D
// (t < 4.5e15 10^-D) no other decimal of as few digits reads back to t. The shortest text is then
// that decimal itself (trailing zeros dropped), which integer arithmetic writes faster than
// Dragonbox; elsewhere Dragonbox writes it.
class TimeColumn {
 public:
  explicit TimeColumn(double fs) : fs_(fs) {
    if (!(fs >= 1.0 && fs <= 1e9 && fs == std::floor(fs))) return;
    const auto f = static_cast<std::uint64_t>(fs);
    std::uint64_t p = 1;
    for (int d = 0; d <= 9; ++d, p *= 10)
      if (p % f == 0) {
        digits_ = d;
        scale_ = p;
        step_ = p / f;
        limit_ = 1e15 / static_cast<double>(p);
        return;
      }
  }

  char* write(char* out, std::size_t k) const {
    const double t = static_cast<double>(k) / fs_;
    if (digits_ < 0 || !(t >= 1e-4 && t < limit_)) return write_shortest(out, t);
    const std::uint64_t n = static_cast<std::uint64_t>(k) * step_;
    const std::uint64_t ip = n / scale_;
    std::uint64_t frac = n % scale_;
    out = std::to_chars(out, out + 24, ip).ptr;
    if (frac == 0) return out;
    int len = digits_;
    while (frac % 10 == 0) {
      frac /= 10;
      --len;
    }
    *out++ = '.';
    for (int i = len - 1; i >= 0; --i) {
      out[i] = static_cast<char>('0' + frac % 10);
      frac /= 10;
    }
    return out + len;
  }

 private:
  double fs_;
  int digits_ = -1;
  std::uint64_t scale_ = 1, step_ = 1;
  double limit_ = 0.0;
};

}  // namespace

void write_trace_csv(const Trace& tr, const std::function<void(std::string_view)>& sink) {
  const std::size_t count = tr.size();
  const bool adc = !tr.adc_code.empty();
  constexpr std::size_t chunk = 256 * 1024, row_max = 7 * shortest_max_chars + 12;
  std::unique_ptr<char[]> buf(new char[chunk]);
  const bool temp = !tr.temperature_c.empty(), temp_v = !tr.temp_v.empty(), self_test = !tr.self_test.empty();
  const std::string header = std::string("time_s,rate_true_dps,rate_ref_dps,output_v") + (adc ? ",adc_code" : "") +
                             (temp ? ",temperature_c" : "") + (temp_v ? ",temp_v" : "") +
                             (self_test ? ",self_test" : "") + "\n";
  char* const begin = buf.get();
  char* const limit = begin + chunk - row_max;
  std::memcpy(begin, header.data(), header.size());
  char* p = begin + header.size();
  CachedNumber rate_true, rate_ref;
  std::int64_t last_code = 0;
  std::size_t code_len = 0;
  char code_text[24];
  const TimeColumn time(tr.sample_rate_hz);
  for (std::size_t k = 0; k < count; ++k) {
    p = time.write(p, k);
    *p++ = ',';
    p = rate_true.write(p, tr.rate_true_dps[k]);
    *p++ = ',';
    const double ref = tr.rate_ref_dps[k];
    if (rate_true.same(ref)) {
      std::memcpy(p, rate_true.text(), rate_true.size());
      p += rate_true.size();
    } else {
      p = rate_ref.write(p, ref);
    }
    *p++ = ',';
    p = write_shortest(p, tr.output_v[k]);
    if (adc) {
      *p++ = ',';
      const std::int64_t code = tr.adc_code[k];
      if (code_len == 0 || code != last_code) {
        last_code = code;
        code_len = static_cast<std::size_t>(std::to_chars(code_text, code_text + sizeof code_text, code).ptr - code_text);
      }
      std::memcpy(p, code_text, code_len);
      p += code_len;
    }
    if (temp) {
      *p++ = ',';
      p = write_shortest(p, tr.temperature_c[k]);
    }
    if (temp_v) {
      *p++ = ',';
      p = write_shortest(p, tr.temp_v[k]);
    }
    if (self_test) {  // 0 none, 1 ST1, 2 ST2
      *p++ = ',';
      *p++ = static_cast<char>('0' + tr.self_test[k]);
    }
    *p++ = '\n';
    if (p >= limit) {
      sink(std::string_view(begin, static_cast<std::size_t>(p - begin)));
      p = begin;
    }
  }
  if (p > begin) sink(std::string_view(begin, static_cast<std::size_t>(p - begin)));
}

std::string trace_csv(const Trace& tr) {
  std::string out;
  // One reservation near the final size.
  const std::size_t estimate = 64 + tr.size() * (tr.adc_code.empty() ? 40 : 46);
  out.reserve(estimate);
  write_trace_csv(tr, [&out](std::string_view piece) { out.append(piece); });
  return out;
}

}  // namespace gyrochain
