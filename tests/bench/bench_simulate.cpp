// Benchmarks of the time simulation: 1000 s at 1 kHz with noise (exact and odeint), trace CSV writing.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <string_view>

#include "gyrochain/chain.hpp"
#include "gyrochain/simulate.hpp"
#include "gyrochain/trace_csv.hpp"

namespace {

gyrochain::Design adxrs150_design() { return gyrochain::load_design(std::string(GYROCHAIN_SOURCE_DIR) + "/designs/adxrs150.json"); }

void BM_simulate_exact_1000s(benchmark::State& state) {
  const auto d = adxrs150_design();
  const auto p = gyrochain::constant_profile(100.0, 1000.0);
  gyrochain::SimulationOptions o;
  for (auto _ : state) benchmark::DoNotOptimize(gyrochain::simulate(gyrochain::make_chain(d), p, o).samples);
  state.SetItemsProcessed(state.iterations() * 1'000'001);
}
BENCHMARK(BM_simulate_exact_1000s)->Unit(benchmark::kMillisecond);

void BM_simulate_odeint_1000s(benchmark::State& state) {
  const auto d = adxrs150_design();
  const auto p = gyrochain::constant_profile(100.0, 1000.0);
  gyrochain::SimulationOptions o;
  o.method = gyrochain::Integrator::odeint;
  for (auto _ : state) benchmark::DoNotOptimize(gyrochain::simulate(gyrochain::make_chain(d), p, o).samples);
  state.SetItemsProcessed(state.iterations() * 1'000'001);
}
BENCHMARK(BM_simulate_odeint_1000s)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_trace_csv_1000s(benchmark::State& state) {
  const auto r = gyrochain::simulate(gyrochain::make_chain(adxrs150_design()), gyrochain::constant_profile(100.0, 1000.0), {});
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string csv = gyrochain::trace_csv(r.trace);
    bytes = csv.size();
    benchmark::DoNotOptimize(csv.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes));
}
BENCHMARK(BM_trace_csv_1000s)->Unit(benchmark::kMillisecond);

// What `simulate --out` does: the CSV in 256 KiB pieces from one reused buffer, here counted
// instead of written (BM_trace_csv_file_1000s adds the write to a file).
void BM_trace_csv_stream_1000s(benchmark::State& state) {
  const auto r = gyrochain::simulate(gyrochain::make_chain(adxrs150_design()), gyrochain::constant_profile(100.0, 1000.0), {});
  std::size_t bytes = 0;
  for (auto _ : state) {
    bytes = 0;
    gyrochain::write_trace_csv(r.trace, [&bytes](std::string_view piece) {
      bytes += piece.size();
      benchmark::DoNotOptimize(piece.data());
    });
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes));
}
BENCHMARK(BM_trace_csv_stream_1000s)->Unit(benchmark::kMillisecond);

void BM_trace_csv_file_1000s(benchmark::State& state) {
  const auto r = gyrochain::simulate(gyrochain::make_chain(adxrs150_design()), gyrochain::constant_profile(100.0, 1000.0), {});
  const std::string path = std::filesystem::temp_directory_path() / "gyrochain_bench_trace.csv";
  std::size_t bytes = 0;
  for (auto _ : state) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) {
      state.SkipWithError("cannot write the temporary file");
      break;
    }
    bytes = 0;
    gyrochain::write_trace_csv(r.trace, [&](std::string_view piece) {
      bytes += std::fwrite(piece.data(), 1, piece.size(), f);
    });
    std::fclose(f);
  }
  std::remove(path.c_str());
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes));
}
BENCHMARK(BM_trace_csv_file_1000s)->Unit(benchmark::kMillisecond);

}  // namespace
