// `gyrochain response DESIGN`: frequency response sweep (gain, dB, phase, group delay).
#include <algorithm>
#include <memory>
#include <string_view>
#include <thread>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "common.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/numfmt.hpp"
#include "gyrochain/transfer.hpp"

namespace gyrochain::cli {

namespace {

struct ResponseOptions {
  std::string design;
  std::string from = "0.1";
  std::string to = "10k";
  long points = 61;
  bool json = false;
  bool csv = false;
};


// Format rows into one buffer per thread (this sweep is the inner loop of the calculators),
// then write the buffers in order.
void print_csv_rows(const std::vector<ResponsePoint>& pts) {
  constexpr std::size_t row_room = 5 * (shortest_max_chars + 1);
  const std::size_t n = pts.size();
  const std::size_t threads = n >= 8192 ? 2 : 1;
  std::vector<std::unique_ptr<char[]>> bufs(threads);
  std::vector<std::size_t> used(threads);
  auto format = [&](std::size_t t) {
    const std::size_t begin = n * t / threads, end = n * (t + 1) / threads;
    bufs[t] = std::make_unique_for_overwrite<char[]>((end - begin) * row_room);
    char* p = bufs[t].get();
    for (std::size_t i = begin; i < end; ++i) {
      const auto& pt = pts[i];
      p = write_shortest(p, pt.frequency_hz);
      *p++ = ',';
      p = write_shortest(p, pt.gain_v_per_dps);
      *p++ = ',';
      p = write_shortest(p, pt.magnitude_db);
      *p++ = ',';
      p = write_shortest(p, pt.phase_deg);
      *p++ = ',';
      p = write_shortest(p, pt.group_delay_s);
      *p++ = '\n';
    }
    used[t] = static_cast<std::size_t>(p - bufs[t].get());
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(format, t);
  format(0);
  for (auto& th : pool) th.join();
  for (std::size_t t = 0; t < threads; ++t) print(std::string_view(bufs[t].get(), used[t]));
}

void run_response(const ResponseOptions& o) {
  if (o.json && o.csv) throw InputError("--json and --csv: choose one");
  const double from = option_value("--from", o.from, Unit::hertz);
  const double to = option_value("--to", o.to, Unit::hertz);
  if (o.points < 1) throw InputError("--points: must be >= 1, got " + std::to_string(o.points));
  if (o.points > 10'000'000) throw InputError("--points: must be <= 10000000, got " + std::to_string(o.points));
  const Design d = load_design_arg(o.design);
  const Transfer tf(chain_state_space(d), 0);
  const auto pts = sweep(tf, from, to, o.points);
  if (o.json) {
    nlohmann::json arr = nlohmann::json::array();
    for (const auto& p : pts)
      arr.push_back({{"frequency_hz", p.frequency_hz},
                     {"gain_v_per_dps", p.gain_v_per_dps},
                     {"magnitude_db", p.magnitude_db},
                     {"phase_deg", p.phase_deg},
                     {"group_delay_s", p.group_delay_s}});
    print_json({{"design", d.name}, {"output_node", d.output}, {"points", arr}});
    return;
  }
  std::string out;
  if (o.csv) {
    print("frequency_hz,gain_v_per_dps,magnitude_db,phase_deg,group_delay_s\n");
    print_csv_rows(pts);
    return;
  } else {
    out += fmt::format("{:>14} {:>16} {:>12} {:>12} {:>14}\n", "frequency_hz", "gain_mv_per_dps",
                       "magnitude_db", "phase_deg", "group_delay_s");
    for (const auto& p : pts)
      out += fmt::format("{:>14.6g} {:>16.6g} {:>12.4f} {:>12.4f} {:>14.6g}\n", p.frequency_hz,
                         p.gain_v_per_dps * 1e3, p.magnitude_db, p.phase_deg, p.group_delay_s);
  }
  print(out);
}

}  // namespace

void setup_response(CLI::App& app) {
  auto opt = std::make_shared<ResponseOptions>();
  CLI::App* sub = app.add_subcommand("response", "Frequency response of the chain to the rate input, log-spaced");
  sub->add_option("design", opt->design, "Design file (JSON)")->required();
  sub->add_option("--from", opt->from, "Lowest frequency (Hz, suffixes allowed)")->capture_default_str();
  sub->add_option("--to", opt->to, "Highest frequency (Hz, suffixes allowed)")->capture_default_str();
  sub->add_option("--points", opt->points, "Number of log-spaced points")->capture_default_str();
  sub->add_flag("--json", opt->json, "Print {\"points\": [...]} as JSON");
  sub->add_flag("--csv", opt->csv, "Print CSV");
  sub->callback([opt] { run_response(*opt); });
}

}  // namespace gyrochain::cli
