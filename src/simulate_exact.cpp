// Exact FOH discretization of the chain (matrix exponential) and its recurrence (Eq. 4.3).
#include "simulate_exact.hpp"

#include <cmath>
#include <utility>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "gyrochain/error.hpp"
#include "gyrochain/units.hpp"
#include "gyrochain/simulate.hpp"

namespace gyrochain::detail {

FohDiscretization discretize_foh(const StateSpace& ss, double h) {
  const Eigen::Index n = ss.order();
  if (!(h > 0.0) || !std::isfinite(h)) throw InputError("h_s", "must be > 0 s, got " + format_shortest(h));
  // Eq. 4.3: z = [x; u0; r; s], u0' = 0, r' = s/h, s' = 0 with s = r[k+1] - r[k]; the top rows of
  // exp(M h) map [x[k]; 1; r[k]; s] to x[k+1].
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n + 3, n + 3);
  m.topLeftCorner(n, n) = ss.a;
  m.block(0, n, n, 1) = ss.b.col(0);
  m.block(0, n + 1, n, 1) = ss.b.col(1);
  m(n + 1, n + 2) = 1.0 / h;
  const Eigen::MatrixXd e = (m * h).exp();
  if (!e.allFinite()) throw NumericalError("matrix exponential of the chain is not finite (unstable poles?)");
  FohDiscretization d;
  d.phi = e.topLeftCorner(n, n);
  d.gamma0 = e.block(0, n, n, 1);
  const Eigen::VectorXd g_hold = e.block(0, n + 1, n, 1);
  d.gamma2 = e.block(0, n + 2, n, 1);
  d.gamma1 = g_hold - d.gamma2;
  return d;
}

Eigen::VectorXd steady_state(const StateSpace& ss, double rate_dps) {
  const Eigen::Index n = ss.order();
  if (n == 0) return Eigen::VectorXd(0);
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(ss.a);
  if (!lu.isInvertible())
    throw NumericalError("the circuit has no DC steady state to start the simulation from (singular A)");
  const Eigen::VectorXd rhs = ss.b.col(0) + ss.b.col(1) * rate_dps;
  return -lu.solve(rhs);
}

FohRecurrence::FohRecurrence(const StateSpace& ss, double fs) : ss_(ss), n_(static_cast<std::size_t>(ss.order())) {
  const FohDiscretization d = discretize_foh(ss, 1.0 / fs);
  const auto p = static_cast<std::size_t>(ss.c.rows());
  // Row-major copies so the loop reads contiguous memory; n is small (2 to a few).
  phi_.resize(n_ * n_);
  c_.resize(p * n_);
  for (std::size_t i = 0; i < n_; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    for (std::size_t j = 0; j < n_; ++j) phi_[i * n_ + j] = d.phi(ii, static_cast<Eigen::Index>(j));
    g0_.push_back(d.gamma0(ii));
    g1_.push_back(d.gamma1(ii));
    g2_.push_back(d.gamma2(ii));
  }
  for (std::size_t i = 0; i < p; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    for (std::size_t j = 0; j < n_; ++j) c_[i * n_ + j] = ss.c(ii, static_cast<Eigen::Index>(j));
    d0_.push_back(ss.d(ii, 0));
    d1_.push_back(ss.d(ii, 1));
  }
  xn_.resize(n_);
}

void FohRecurrence::run(const double* r, std::size_t m, std::size_t outputs, double* y) {
  if (m == 0) return;
  if (!started_) {
    const Eigen::VectorXd x0 = steady_state(ss_, r[0]);
    x_.assign(x0.data(), x0.data() + n_);
  }
  // Raw pointers in locals: the compiler then keeps them in registers across the writes to y.
  const std::size_t n = n_;
  const double *phi = phi_.data(), *c = c_.data(), *g0 = g0_.data(), *g1 = g1_.data(), *g2 = g2_.data();
  const double *d0 = d0_.data(), *d1 = d1_.data();
  double* x = x_.data();
  double* xn = xn_.data();
  double rp = r_prev_;
  for (std::size_t i = 0; i < m; ++i) {
    const double rk = r[i];
    if (started_) {  // x[k] from x[k-1], r[k-1] and r[k]; sample 0 is the steady state itself
      for (std::size_t a = 0; a < n; ++a) {
        double v = g0[a] + g1[a] * rp + g2[a] * rk;
        for (std::size_t b = 0; b < n; ++b) v += phi[a * n + b] * x[b];
        xn[a] = v;
      }
      std::swap(x, xn);
    }
    started_ = true;
    for (std::size_t o = 0; o < outputs; ++o) {
      double v = d0[o] + d1[o] * rk;
      for (std::size_t b = 0; b < n; ++b) v += c[o * n + b] * x[b];
      y[i * outputs + o] = v;
    }
    rp = rk;
  }
  r_prev_ = rp;
  if (x != x_.data()) x_.swap(xn_);
}

Eigen::MatrixXd simulate_exact(const StateSpace& ss, const std::vector<double>& r, double fs) {
  const Eigen::Index p = ss.c.rows();
  Eigen::MatrixXd out(p, static_cast<Eigen::Index>(r.size()));
  if (r.empty()) return out;
  FohRecurrence rec(ss, fs);
  rec.run(r.data(), r.size(), static_cast<std::size_t>(p), out.data());
  return out;
}

}  // namespace gyrochain::detail
