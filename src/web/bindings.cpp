// The page's module (embind): a thin layer like the CLI, JSON text in and JSON text out, through
// the same builders as the CLI's --json (src/present/). Every call returns a JSON text; a bad
// input returns {"error": "<the CLI's message>", "field": "<JSON pointer or flag>"} instead of
// throwing, so no exception crosses into the page. The shipped designs and parts are embedded
// in the module's file system at build time (/designs, /designs/parts, /parts).
#include <algorithm>
#include <filesystem>
#include <string>

#include <emscripten/bind.h>
#include <nlohmann/json.hpp>

#include "present/json_out.hpp"
#include "gyrochain/design.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/spice.hpp"
#include "gyrochain/units.hpp"
#include "gyrochain/version.hpp"

namespace gyrochain::web {

namespace {

// The field a message is about: a library parameter, a flag ("--bandwidth: ...") or the JSON
// pointer after the design's origin ("designs/x.json: /external/cout/value: ...").
std::string field_of(const std::string& message, const std::string& origin) {
  std::string rest = message;
  if (!origin.empty() && rest.rfind(origin + ": ", 0) == 0) rest = rest.substr(origin.size() + 2);
  if (rest.empty() || (rest[0] != '/' && rest[0] != '-')) return "";
  const auto colon = rest.find(": ");
  return colon == std::string::npos ? "" : rest.substr(0, colon);
}

std::string error_text(const std::string& message, const std::string& field) {
  return nlohmann::json({{"error", message}, {"field", field}}).dump();
}

// Run f (which returns the answer's JSON) and turn every error into the error object.
template <class F>
std::string answer(const std::string& origin, F&& f) {
  try {
    return f().dump();
  } catch (const InputError& e) {
    return error_text(e.what(), e.parameter().empty() ? field_of(e.what(), origin) : e.parameter());
  } catch (const Error& e) {
    return error_text(e.what(), field_of(e.what(), origin));
  } catch (const std::exception& e) {
    return error_text(std::string("internal error: ") + e.what(), "");
  }
}

// A numeric argument as the CLI's option_value reads it: engineering suffixes, the flag named.
double value_of(const std::string& flag, const std::string& text, Unit unit) {
  try {
    return parse_value(text, unit);
  } catch (const InputError& e) {
    throw InputError(flag + ": " + e.what());
  }
}

Design design_of(const std::string& text, const std::string& origin) { return parse_design(text, origin); }

std::string info(const std::string& text, const std::string& origin) {
  return answer(origin, [&] {
    const Design d = design_of(text, origin);
    return present::info_json(d, summarize(d));
  });
}

std::string response(const std::string& text, const std::string& origin, double from_hz, double to_hz,
                     int points) {
  return answer(origin, [&] {
    const Design d = design_of(text, origin);
    const Transfer tf(chain_state_space(d), 0);
    return present::response_json(d, sweep(tf, from_hz, to_hz, points));
  });
}

// step --json's object (step_response at its default sample rate, as the CLI), and a curve to
// plot as the report draws it: "time_s" and "output_v" sampled 20 times faster than the fastest
// pole (at most 1e5 Hz) over max(5 settling times, 10/bandwidth).
std::string step(const std::string& text, const std::string& origin, double rate_dps) {
  return answer(origin, [&] {
    const Design d = design_of(text, origin);
    const ChainSummary s = summarize(d);
    nlohmann::json j = present::step_json(d, step_response(d, rate_dps));
    const double fs = std::min(1e5, 20.0 * std::max(1.0, s.poles_hz.empty() ? 1.0 : s.poles_hz.back()));
    const double duration =
        std::max(5.0 * j["analytic"]["settling_time_s"].get<double>(), 10.0 / s.bandwidth_hz);
    const StepComparison curve = step_response(d, rate_dps, fs, duration);
    j["time_s"] = curve.time_s;
    j["output_v"] = curve.output_v;
    return j;
  });
}

std::string cout_for(const std::string& text, const std::string& origin, const std::string& bandwidth,
                     const std::string& series_name) {
  return answer(origin, [&] {
    const double target = value_of("--bandwidth", bandwidth, Unit::hertz);
    if (!(target > 0.0)) throw InputError("--bandwidth: must be > 0 Hz, got " + bandwidth);
    ESeries series;
    try {
      series = parse_eseries(series_name);
    } catch (const InputError& e) {
      throw InputError(std::string("--series: ") + e.what());
    }
    const Design d = design_of(text, origin);
    try {
      return present::cout_json(d, series, design_cout(d, target, series));
    } catch (const InputError& e) {
      throw InputError(std::string("--bandwidth: ") + e.what());
    }
  });
}

std::string rnull_for(const std::string& text, const std::string& origin, const std::string& min_dps,
                      const std::string& max_dps) {
  return answer(origin, [&] {
    RnullRequest q;
    q.range_min_dps = value_of("--range", min_dps, Unit::dps);
    q.range_max_dps = value_of("--range", max_dps, Unit::dps);
    if (!(*q.range_min_dps < *q.range_max_dps))
      throw InputError("--range: MIN must be below MAX, got " + min_dps + ":" + max_dps);
    if (*q.range_min_dps > 0.0 || *q.range_max_dps < 0.0)
      throw InputError("--range: must contain 0 deg/s (the null is the output at rest), got " + min_dps + ":" +
                       max_dps);
    const Design d = design_of(text, origin);
    try {
      return present::rnull_json(d, design_rnull(d, q));
    } catch (const InputError& e) {
      if (e.parameter() != "range_dps") throw;
      throw InputError("--range: " + e.detail() + "; --force designs it anyway");
    }
  });
}

std::string range_for(const std::string& text, const std::string& origin, const std::string& full_scale) {
  return answer(origin, [&] {
    RangeRequest q;
    q.full_scale_dps = value_of("--full-scale", full_scale, Unit::dps);
    if (!(*q.full_scale_dps > 0.0)) throw InputError("--full-scale: must be > 0 deg/s, got " + full_scale);
    q.series = ESeries::e96;
    q.rext_tolerance = 0.01;
    const Design d = design_of(text, origin);
    try {
      return present::range_json(d, q, design_range(d, q));
    } catch (const InputError& e) {
      if (e.parameter() == "rext_ohm" || e.parameter() == "full_scale_dps")
        throw InputError((e.parameter() == "rext_ohm" ? "--rext: " : "--full-scale: ") + e.detail() +
                         "; --force fits it anyway");
      throw InputError("--full-scale: " + std::string(e.what()));
    }
  });
}

std::string tolerance(const std::string& text, const std::string& origin, int trials, double seed) {
  return answer(origin, [&] {
    ToleranceOptions t;
    t.trials = trials;
    t.seed = static_cast<std::uint64_t>(seed);
    t.threads = 1;  // the page has no workers
    const Design d = design_of(text, origin);
    return present::tolerance_json(d, t, run_tolerance(d, t));
  });
}

std::string spice(const std::string& text, const std::string& origin) {
  return answer(origin, [&] {
    const Design d = design_of(text, origin);
    return nlohmann::json({{"deck", spice_deck(d, SpiceOptions{})}});
  });
}

// The exact, self-contained design file of the page's design (the export).
std::string design_file(const std::string& text, const std::string& origin) {
  return answer(origin, [&] { return nlohmann::json({{"design_json", design_json(design_of(text, origin))}}); });
}

// Every *.json in an embedded folder, by file name without ".json", as the file's text.
nlohmann::json folder_json(const char* dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  nlohmann::json j = nlohmann::json::object();
  for (const auto& f : files) j[f.stem().string()] = read_text_file(f.string());
  return j;
}

std::string parts() {
  return answer("", [] { return folder_json("/designs/parts"); });
}

std::string designs() {
  return answer("", [] { return folder_json("/designs"); });
}

std::string version() { return gyrochain::version; }

}  // namespace

}  // namespace gyrochain::web

EMSCRIPTEN_BINDINGS(gyrochain) {
  using namespace gyrochain::web;
  emscripten::function("info", &info);
  emscripten::function("response", &response);
  emscripten::function("step", &step);
  emscripten::function("cout", &cout_for);
  emscripten::function("rnull", &rnull_for);
  emscripten::function("range", &range_for);
  emscripten::function("tolerance", &tolerance);
  emscripten::function("spice", &spice);
  emscripten::function("designFile", &design_file);
  emscripten::function("parts", &parts);
  emscripten::function("designs", &designs);
  emscripten::function("version", &version);
}
