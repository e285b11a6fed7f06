// JSON objects of the CLI: the presentation layer's builders (src/present/json_out.hpp, shared
// with the page) and the two that only the CLI and `gyrochain report` use.
#pragma once

#include <nlohmann/json.hpp>

#include "present/json_out.hpp"
#include "gyrochain/allan.hpp"
#include "gyrochain/calibrate.hpp"

namespace gyrochain::cli {

using namespace gyrochain::present;

/// `gyrochain calibrate --json` (src/cli/cmd_calibrate.cpp).
nlohmann::json calibration_json(const Calibration& calibration);

/// `gyrochain allan --json` (src/cli/cmd_allan.cpp); `column` names the data column.
nlohmann::json allan_json(const AllanResult& allan, const std::string& column);

}  // namespace gyrochain::cli
