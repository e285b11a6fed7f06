// Where shipped data (part files, the op-amp catalogue) is looked up after the user's own
// directories: the source tree's designs/ (for a build-tree binary), then the installed data
// directory (CMakeLists.txt sets both).
#pragma once

#include <filesystem>
#include <vector>

#ifndef GYROCHAIN_BUILD_DATA_DIR
#define GYROCHAIN_BUILD_DATA_DIR ""
#endif
#ifndef GYROCHAIN_INSTALL_DATA_DIR
#define GYROCHAIN_INSTALL_DATA_DIR ""
#endif

namespace gyrochain::detail {

/// The build tree's and the installed data directory, in that order, the unset ones left out.
inline std::vector<std::filesystem::path> shipped_data_dirs() {
  std::vector<std::filesystem::path> dirs;
  for (const char* data : {GYROCHAIN_BUILD_DATA_DIR, GYROCHAIN_INSTALL_DATA_DIR})
    if (*data != '\0') dirs.emplace_back(data);
  return dirs;
}

}  // namespace gyrochain::detail
