// Benchmarks of the time simulation: 1000 s at 1 kHz with noise (exact and odeint), trace CSV writing.
#include <benchmark/benchmark.h>

#include "gyrochain/simulate.hpp"

namespace {

gyrochain::Design chain() { return gyrochain::load_design(std::string(GYROCHAIN_SOURCE_DIR) + "/designs/adxrs150.json"); }

void BM_simulate_exact_1000s(benchmark::State& state) {
  const auto d = chain();
  const auto p = gyrochain::constant_profile(100.0, 1000.0);
  gyrochain::SimulationOptions o;
  for (auto _ : state) benchmark::DoNotOptimize(gyrochain::simulate(d, p, o).samples);
  state.SetItemsProcessed(state.iterations() * 1'000'001);
}
BENCHMARK(BM_simulate_exact_1000s)->Unit(benchmark::kMillisecond);

void BM_simulate_odeint_1000s(benchmark::State& state) {
  const auto d = chain();
  const auto p = gyrochain::constant_profile(100.0, 1000.0);
  gyrochain::SimulationOptions o;
  o.method = gyrochain::Integrator::odeint;
  for (auto _ : state) benchmark::DoNotOptimize(gyrochain::simulate(d, p, o).samples);
  state.SetItemsProcessed(state.iterations() * 1'000'001);
}
BENCHMARK(BM_simulate_odeint_1000s)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_trace_csv_1000s(benchmark::State& state) {
  const auto r = gyrochain::simulate(chain(), gyrochain::constant_profile(100.0, 1000.0), {});
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string csv = gyrochain::trace_csv(r.trace);
    bytes = csv.size();
    benchmark::DoNotOptimize(csv.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes));
}
BENCHMARK(BM_trace_csv_1000s)->Unit(benchmark::kMillisecond);

}  // namespace
