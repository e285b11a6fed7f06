// Whole-file reads of the text inputs (JSON files: designs, parts, profiles, calibrations,
// requirements, op-amps), bounded so a wrong file cannot fill memory.
#include "text_file.hpp"

#include <filesystem>
#include <fstream>

#include "gyrochain/error.hpp"
#include "json_reader.hpp"

namespace gyrochain {

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot be read");
  // Read one byte past the cap, no more: a wrong file (a log, /dev/zero) must not fill memory.
  std::string text;
  char chunk[1 << 16];
  while (text.size() <= detail::max_json_bytes && in.read(chunk, sizeof chunk).gcount() > 0)
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw InputError(path + ": read error");
  if (text.size() > detail::max_json_bytes)
    throw InputError(path + ": more than the " + std::to_string(detail::max_json_bytes >> 20) +
                     " MiB a JSON input may have (is it the right file?)");
  return text;
}

}  // namespace gyrochain
