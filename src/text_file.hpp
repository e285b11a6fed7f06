// Internal: a text input read whole, bounded by the JSON size cap (json_reader.hpp).
#pragma once

#include <string>

namespace gyrochain {

/// Read a whole file as text, at most detail::max_json_bytes of it.
/// @throws InputError naming the path when it is missing, a directory, unreadable or too large.
std::string read_text_file(const std::string& path);

}  // namespace gyrochain
