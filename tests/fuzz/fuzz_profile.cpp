// libFuzzer harness: the rate-profile loader and the profile's rate and reading windows.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "gyrochain/error.hpp"
#include "gyrochain/profile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const gyrochain::Profile p = gyrochain::parse_profile(text, "fuzz.json");
    for (int i = 0; i <= 16; ++i) {
      const double r = p.rate(p.duration_s * i / 16.0);
      if (!std::isfinite(r)) std::abort();  // a valid profile gives finite rates
    }
    const auto windows = p.reading_windows();
    (void)windows;
  } catch (const gyrochain::Error&) {
  }
  return 0;
}
