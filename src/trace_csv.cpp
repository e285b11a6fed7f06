// The trace CSV writer: shortest round-trip numbers, streamed in pieces from one buffer.
#include "gyrochain/trace_csv.hpp"

#include <charconv>
#include <cstdint>
#include <cstring>
#include <memory>

#include "numfmt.hpp"

namespace gyrochain {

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
  std::int64_t last_code = 0;
  std::size_t code_len = 0;
  char code_text[24];
  for (std::size_t k = 0; k < count; ++k) {
    p = write_shortest(p, static_cast<double>(k) / tr.sample_rate_hz);
    *p++ = ',';
    p = write_shortest(p, tr.rate_true_dps[k]);
    *p++ = ',';
    p = write_shortest(p, tr.rate_ref_dps[k]);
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
