// JSON objects of the CLI: the presentation layer's builders (src/present/json_out.hpp, shared
// with the page and the Python module), in gyrochain::present; each command file names that
// namespace itself (no using-directive in a header).
#pragma once

#include <nlohmann/json.hpp>

#include "present/json_out.hpp"
