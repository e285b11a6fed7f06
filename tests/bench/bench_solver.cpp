// Benchmark: netlist analysis at scale (issue 25 item 6): `info`'s summary of a 201-element
// design (the ADXRS150 and a ladder of 96 RC stages), its state space alone, and the state space of
// a 601-element ladder (296 stages, 306 MNA unknowns) by the sparse and the dense factorization
// (Eq. 3.10). tests/solver_scale_test.cpp checks the answers and the paths; the times are these.
#include <benchmark/benchmark.h>

#include <string>

#include "../rc_ladder.hpp"
#include "gyrochain/chain.hpp"
#include "gyrochain/netlist.hpp"
#include "gyrochain/transfer.hpp"
#include "statespace_plan.hpp"

namespace {

const std::string design_path = std::string(GYROCHAIN_SOURCE_DIR) + "/designs/adxrs150.json";

void BM_LadderSummary201(benchmark::State& state) {
  const gyrochain::Design d = gyrochain::test::rc_ladder(design_path, 96);
  for (auto _ : state) {
    auto s = gyrochain::summarize(gyrochain::make_chain(d));
    benchmark::DoNotOptimize(s.bandwidth_hz);
  }
}
BENCHMARK(BM_LadderSummary201)->Unit(benchmark::kMillisecond);

void BM_LadderStateSpace201(benchmark::State& state) {
  const gyrochain::Design d = gyrochain::test::rc_ladder(design_path, 96);
  for (auto _ : state) {
    auto ss = gyrochain::chain_state_space(d);
    benchmark::DoNotOptimize(ss.a.data());
  }
}
BENCHMARK(BM_LadderStateSpace201)->Unit(benchmark::kMillisecond);

void ladder_state_space_601(benchmark::State& state, gyrochain::detail::Factorization how) {
  const gyrochain::Design d = gyrochain::test::rc_ladder(design_path, 296);
  const gyrochain::Netlist net = gyrochain::build_netlist(d);
  const gyrochain::detail::StateSpacePlan plan(net, {d.output});
  for (auto _ : state) {
    auto ss = plan.solve(net, how);
    benchmark::DoNotOptimize(ss.a.data());
  }
}
void BM_LadderStateSpace601Sparse(benchmark::State& state) {
  ladder_state_space_601(state, gyrochain::detail::Factorization::sparse);
}
BENCHMARK(BM_LadderStateSpace601Sparse)->Unit(benchmark::kMillisecond);
void BM_LadderStateSpace601Dense(benchmark::State& state) {
  ladder_state_space_601(state, gyrochain::detail::Factorization::dense);
}
BENCHMARK(BM_LadderStateSpace601Dense)->Unit(benchmark::kMillisecond);

}  // namespace
