// The solver at scale (issue 25 item 6): the O(n^3) Lyapunov solve (Eq. 2.8b) and the Hessenberg
// direct solve (Eq. 2.9a) against the dense forms they replaced, on every shipped design to 1e-12,
// and a generated ladder of RC stages with 201 elements.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/LU>

#include "gyrochain/chain.hpp"
#include "gyrochain/design.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/netlist.hpp"
#include "gyrochain/statespace.hpp"
#include "gyrochain/transfer.hpp"
#include "hessenberg_response.hpp"
#include "lyapunov.hpp"
#include "statespace_plan.hpp"
#include "rc_ladder.hpp"
#include "test_util.hpp"
#include "design_shortcuts.hpp"

using namespace gyrochain;
using gyrochain::test::source_path;

namespace {

// The Kronecker form the noise bandwidth used before Eq. 2.8b: (I (x) A + A (x) I) vec P = -vec(b b^T),
// a dense n^2 x n^2 full-pivot LU (O(n^6) time, O(n^4) memory).
Eigen::MatrixXd kronecker_gramian(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) {
  const Eigen::Index n = a.rows();
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd k(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      k.block(i * n, j * n, n, n) = a(i, j) * eye + (i == j ? a : Eigen::MatrixXd::Zero(n, n));
  const Eigen::MatrixXd bbt = b * b.transpose();
  const Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(bbt.data(), n * n);
  const Eigen::VectorXd pv = k.fullPivLu().solve(rhs);
  return Eigen::Map<const Eigen::MatrixXd>(pv.data(), n, n);
}

// The direct solve before Eq. 2.9a's Hessenberg form: a dense partial-pivot LU of sI - A.
std::complex<double> dense_response(const StateSpace& ss, double f_hz) {
  using cd = std::complex<double>;
  Eigen::MatrixXcd m = -ss.a.cast<cd>();
  m.diagonal().array() += cd(0.0, 2.0 * std::numbers::pi * f_hz);
  const Eigen::VectorXcd x = Eigen::PartialPivLU<Eigen::MatrixXcd>(m).solve(ss.b.col(1).cast<cd>());
  return (ss.c.row(0).cast<cd>() * x)(0) + ss.d(0, 1);
}

}  // namespace

TEST_CASE("the Schur Lyapunov solve equals the Kronecker form on every shipped design (Eq. 2.8b)",
          "[solver_scale]") {
  for (const auto& path : test::shipped_designs()) {
    INFO(path);
    const StateSpace ss = chain_state_space(load_design(path));
    const Eigen::MatrixXd p = detail::lyapunov_gramian(ss.a, ss.b.col(1));
    const Eigen::MatrixXd k = kronecker_gramian(ss.a, ss.b.col(1));
    const double cpc = (ss.c.row(0) * p * ss.c.row(0).transpose())(0);
    const double ckc = (ss.c.row(0) * k * ss.c.row(0).transpose())(0);
    INFO("C P C^T " << cpc << " vs " << ckc);
    CHECK(std::fabs(cpc / ckc - 1.0) < 1e-12);
    CHECK((p - k).norm() <= 1e-12 * k.norm());
  }
}

TEST_CASE("the Hessenberg direct solve equals the dense LU on every shipped design (Eq. 2.9a)", "[solver_scale]") {
  for (const auto& path : test::shipped_designs()) {
    INFO(path);
    const StateSpace ss = chain_state_space(load_design(path));
    const detail::HessenbergForm f = detail::hessenberg_form(ss.a, ss.b.col(1), ss.c.row(0));
    double worst = 0.0;
    for (double hz = 1e-2; hz <= 1e9; hz *= 1.2589254117941673) {
      std::complex<double> h, dh;
      detail::hessenberg_response(f, std::complex<double>(0.0, 2.0 * std::numbers::pi * hz), h, &dh);
      h += ss.d(0, 1);
      worst = std::max(worst, std::abs(h / dense_response(ss, hz) - 1.0));
    }
    INFO("worst " << worst);
    CHECK(worst < 1e-12);
  }
}

// Its time is scripts/bench's (the 201-element `info` row) and tests/bench/bench_solver.cpp's, not
// this test's: here the summary takes the O(n^3) paths (the dense Kronecker Lyapunov alone took
// 162 s at 50 stages) and the answers are right.
TEST_CASE("a ladder of 96 RC stages (201 elements) summarizes through the Schur Gramian and the Hessenberg solve",
          "[solver_scale]") {
  const Design d = test::rc_ladder(source_path("designs/adxrs150.json"), 96);
  REQUIRE(build_netlist(d).elements().size() == 201);
  const Chain chain = make_chain(d);
  const ChainSummary s = summarize(chain);
  const StateSpace& cs = chain.state_space();
  // 106 MNA unknowns: below Eq. 3.10's threshold, so the automatic factorization is the dense one.
  {
    const detail::StateSpacePlan plan(chain.netlist(), cs.outputs);
    const StateSpace dn = plan.solve(chain.netlist(), detail::Factorization::dense);
    CHECK(cs.a == dn.a);
    CHECK(cs.c == dn.c);
  }
  // The summary's noise bandwidth is Eq. 2.8 on the Bartels-Stewart Gramian (Eq. 2.8b), bit for
  // bit: any other Lyapunov solve (the O(n^6) Kronecker form) rounds differently.
  REQUIRE(s.noise_bandwidth_hz);
  {
    const Eigen::MatrixXd pm = detail::lyapunov_gramian(cs.a, cs.b.col(1));
    const double h0 = s.gain_reference.gain_v_per_dps;
    const double enbw = (cs.c.row(0) * pm * cs.c.row(0).transpose())(0) / 2.0 / (h0 * h0);
    CHECK(*s.noise_bandwidth_hz == enbw);
  }
  const StateSpace ss = chain_state_space(d);
  CHECK(ss.order() == 98);  // CMID, COUT and one capacitor a stage
  // The DC gain is the chain's: the ladder is unloaded at DC.
  const ChainSummary bare = summarize(load_design(source_path("designs/adxrs150.json")));
  CHECK(s.sensitivity_v_per_dps == Approx(bare.sensitivity_v_per_dps).epsilon(1e-12));
  CHECK(s.null_v == Approx(bare.null_v).epsilon(1e-12));
  // The Gramian solves its Lyapunov equation: a backward error (the residual over 2 |A| |P|, the
  // size of the terms that cancel) at rounding level.
  const Eigen::MatrixXd p = detail::lyapunov_gramian(ss.a, ss.b.col(1));
  const Eigen::MatrixXd bbt = ss.b.col(1) * ss.b.col(1).transpose();
  const double backward = (ss.a * p + p * ss.a.transpose() + bbt).norm() / (2.0 * ss.a.norm() * p.norm());
  INFO("backward error " << backward);
  CHECK(backward <= 1e-12);
  // The Hessenberg response equals the dense LU at 200 elements too.
  const Transfer tf(ss);
  for (const double hz : {1.0, 100.0, 1e4, 1e6}) CHECK(std::abs(tf.response(hz) / dense_response(ss, hz) - 1.0) < 1e-10);
}

TEST_CASE("a netlist over the solver's 1000 elements is refused with the number, naming the file (Eq. 3.9)",
          "[solver_scale]") {
  const Design d = test::rc_ladder(source_path("designs/adxrs150.json"), 496);  // 1001 elements
  REQUIRE(build_netlist(d).elements().size() == 1001);
  CHECK_THROWS_AS(chain_state_space(d), InputError);
  CHECK_THROWS_WITH(chain_state_space(d), Catch::EndsWith("adxrs150.json: netlist: 1001 elements, more than the "
                                                          "solver's 1000 (docs/theory.md Eq. 3.9): split the chain, "
                                                          "or model a repeated section by its closed form"));
}

namespace {

// H(j 2 pi f) of output 0 of a state space, by a dense partial-pivot LU of sI - A.
std::complex<double> ss_response(const StateSpace& ss, double f_hz) { return dense_response(ss, f_hz); }

// The ladder's own closed form: N identical sections R, C driven by an ideal source (the part's
// amplifier holds RATEOUT) and unloaded at the end have the chain matrix T^N, T = [1 + sRC, R;
// sC, 1], and v_out / v_in = 1 / (T^N)_11, multiplied here in long double.
std::complex<long double> ladder_gain(int sections, double r, double c, double f_hz) {
  using cl = std::complex<long double>;
  const cl s(0.0L, 2.0L * std::numbers::pi_v<long double> * static_cast<long double>(f_hz));
  const cl t11 = 1.0L + s * static_cast<long double>(r * c), t12 = static_cast<long double>(r),
           t21 = s * static_cast<long double>(c), t22 = 1.0L;
  cl a = 1.0L, b = 0.0L, cc = 0.0L, d = 1.0L;  // the identity, times T per section
  for (int k = 0; k < sections; ++k) {
    const cl na = a * t11 + b * t21, nb = a * t12 + b * t22, nc = cc * t11 + d * t21, nd = cc * t12 + d * t22;
    a = na, b = nb, cc = nc, d = nd;
  }
  return 1.0L / a;
}

}  // namespace

// Eq. 3.10: above 300 MNA unknowns M is factored by SparseLU and solved for the columns Eq. 3.5
// needs. The same state space as the dense path (forced here on the same netlist), and the
// ladder's closed form behind the bare chain's response.
TEST_CASE("a 200- and a 600-element ladder reduce sparsely to the dense answer and the ladder's closed form (Eq. 3.10)",
          "[solver_scale]") {
  const Design bare = load_design(source_path("designs/adxrs150.json"));
  const Transfer chain(chain_state_space(bare));
  for (const int sections : {96, 296}) {
    const Design d = test::rc_ladder(source_path("designs/adxrs150.json"), sections);
    const Netlist net = build_netlist(d);
    INFO(net.elements().size() << " elements");
    const std::vector<std::string> outs = {d.output};
    const detail::StateSpacePlan plan(net, outs);
    // The time of each path is tests/bench/bench_solver.cpp's (BM_LadderStateSpace601Sparse/Dense).
    const StateSpace sp = plan.solve(net, detail::Factorization::sparse);
    const StateSpace dn = plan.solve(net, detail::Factorization::dense);
    REQUIRE(sp.order() == sections + 2);
    CHECK(sp.states == dn.states);
    CHECK(sp.a.isApprox(dn.a, 1e-10));
    CHECK(sp.b.isApprox(dn.b, 1e-10));
    CHECK(sp.c.isApprox(dn.c, 1e-10));
    CHECK((sp.d - dn.d).norm() <= 1e-10 * std::max(1.0, dn.d.norm()));
    // Above the threshold (the 600-element ladder's 306 unknowns) the automatic choice is the
    // sparse path, below it (106) the dense one: the same bits as each.
    const StateSpace au = plan.solve(net);
    CHECK(au.a == (sections > 200 ? sp.a : dn.a));
    CHECK(au.c == (sections > 200 ? sp.c : dn.c));
    // H = H_chain (bare, dense) x the ladder's closed form, to 1e-9 from 0.1 Hz to 100 kHz.
    for (const double hz : {0.1, 10.0, 1e3, 1e4, 1e5}) {
      const std::complex<double> want =
          chain.response(hz) * std::complex<double>(ladder_gain(sections, 1e3, 1e-9, hz));
      INFO(hz << " Hz: " << ss_response(sp, hz) << " vs " << want);
      CHECK(std::abs(ss_response(sp, hz) / want - 1.0) < 1e-9);
    }
  }
}

TEST_CASE("below the threshold the automatic choice keeps the dense arithmetic (Eq. 3.10)", "[solver_scale]") {
  // Every shipped design is far below 300 unknowns: its state space is the dense path's, bit for bit.
  for (const auto& path : test::shipped_designs()) {
    INFO(path);
    const Chain c = make_chain(load_design(path));
    const detail::StateSpacePlan plan(c.netlist(), c.state_space().outputs);
    const StateSpace au = plan.solve(c.netlist()), dn = plan.solve(c.netlist(), detail::Factorization::dense);
    CHECK(au.a == dn.a);
    CHECK(au.b == dn.b);
    CHECK(au.c == dn.c);
    CHECK(au.d == dn.d);
  }
}
