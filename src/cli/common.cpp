// Shared helpers of the CLI subcommands.
#include "common.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>

#include "gyrochain/error.hpp"
#include "present/requests.hpp"

namespace gyrochain::cli {

double option_value(const std::string& option, const std::string& text, Unit unit) {
  return present::flag_value(option, text, unit);
}

std::vector<std::string> split_colon(const std::string& option, const std::string& text,
                                     std::size_t parts) {
  return present::split_colon(option, text, parts);
}

Design load_design_arg(const std::string& path) { return load_design(path); }

void check_output_path(const std::string& path) {
  if (path == "-") return;
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (fs::is_directory(target, ec)) throw InputError(path + ": is a directory");
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) throw InputError(path + ": directory " + dir.string() + " does not exist");
}

void write_output_stream(const std::string& path,
                         const std::function<void(const std::function<void(std::string_view)>&)>& produce) {
  if (path == "-") {
    produce([](std::string_view piece) { std::fwrite(piece.data(), 1, piece.size(), stdout); });
    std::fflush(stdout);
    return;
  }
  check_output_path(path);
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  const fs::path tmp = dir / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot be written");
    try {
      produce([&out](std::string_view piece) { out.write(piece.data(), static_cast<std::streamsize>(piece.size())); });
    } catch (...) {
      out.close();
      fs::remove(tmp, ec);
      throw;
    }
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      throw InputError(path + ": write failed");
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(path + ": cannot be written");
  }
}

void write_output(const std::string& path, std::string_view content) {
  write_output_stream(path, [content](const std::function<void(std::string_view)>& sink) { sink(content); });
}

void print(std::string_view text) {
  std::fwrite(text.data(), 1, text.size(), stdout);
  std::fflush(stdout);
}

void print_json(const nlohmann::json& j) { print(j.dump(2) + "\n"); }

}  // namespace gyrochain::cli
