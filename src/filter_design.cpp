// All-pole low-pass prototypes and their sections (docs/theory.md Eq. 9.18-9.21).
#include "gyrochain/filter_design.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/core.h>

#include "gyrochain/error.hpp"

namespace gyrochain {

namespace {

using cplx = std::complex<double>;

void check_order(int order) {
  if (order < 1 || order > max_filter_order)
    throw InputError("order", fmt::format("filter order {} is outside 1..{}", order, max_filter_order));
}

cplx poly(const std::vector<double>& a, cplx s) {
  cplx v = 0.0;
  for (std::size_t k = a.size(); k-- > 0;) v = v * s + a[k];
  return v;
}

cplx dpoly(const std::vector<double>& a, cplx s) {
  cplx v = 0.0;
  for (std::size_t k = a.size(); k-- > 1;) v = v * s + static_cast<double>(k) * a[k];
  return v;
}

// All roots of sum a_k s^k by Aberth's simultaneous iteration (cubic convergence on simple roots;
// the reverse Bessel polynomials have only simple roots).
std::vector<cplx> roots(const std::vector<double>& a) {
  const int n = static_cast<int>(a.size()) - 1;
  std::vector<cplx> z(n);
  // Starting points on a circle of the roots' geometric-mean radius, off the real axis.
  const double radius = std::pow(std::abs(a[0] / a[n]), 1.0 / n);
  for (int k = 0; k < n; ++k) z[k] = std::polar(radius, 2.0 * std::numbers::pi * (k + 0.25) / n);
  for (int it = 0; it < 500; ++it) {
    double step = 0.0;
    for (int k = 0; k < n; ++k) {
      const cplx ratio = poly(a, z[k]) / dpoly(a, z[k]);
      cplx sum = 0.0;
      for (int j = 0; j < n; ++j)
        if (j != k) sum += 1.0 / (z[k] - z[j]);
      const cplx w = ratio / (1.0 - ratio * sum);
      z[k] -= w;
      step = std::max(step, std::abs(w) / std::abs(z[k]));
    }
    if (step < 1e-15) break;
  }
  return z;
}

// |H(j w)|^2 of the all-pole filter with these poles (each conjugate pair given once), H(0) = 1.
double magnitude_sq(const std::vector<cplx>& poles, double w) {
  double m = 1.0;
  const cplx s(0.0, w);
  for (const cplx& p : poles) {
    const double f = std::norm(p) / std::norm(s - p);
    m *= p.imag() != 0.0 ? f * std::norm(std::conj(p)) / std::norm(s - std::conj(p)) : f;
  }
  return m;
}

}  // namespace

std::string to_string(FilterResponse r) { return r == FilterResponse::butterworth ? "Butterworth" : "Bessel"; }

std::vector<double> reverse_bessel_coefficients(int order) {
  check_order(order);
  const int n = order;
  std::vector<double> a(n + 1);
  // a_k = (2n - k)! / (2^(n-k) k! (n-k)!), by the recurrence a_{k+1} = a_k 2 (n-k) / ((2n-k) (k+1)).
  double f = 1.0;  // a_0 = (2n)! / (2^n n!)
  for (int i = n + 1; i <= 2 * n; ++i) f *= i;
  f /= std::pow(2.0, n);
  a[0] = f;
  for (int k = 0; k < n; ++k) a[k + 1] = a[k] * 2.0 * (n - k) / ((2.0 * n - k) * (k + 1.0));
  return a;
}

std::vector<std::complex<double>> filter_poles(FilterResponse r, int order) {
  check_order(order);
  const int n = order;
  std::vector<cplx> out;
  if (r == FilterResponse::butterworth) {
    // Eq. 9.18: the left-half-plane poles on the unit circle; k = 1..ceil(n/2) gives Im >= 0.
    for (int k = 1; 2 * k <= n + 1; ++k) {
      cplx p = std::polar(1.0, std::numbers::pi * (2.0 * k + n - 1.0) / (2.0 * n));
      if (std::abs(p.imag()) < 1e-12) p = cplx(p.real(), 0.0);
      out.push_back(p);
    }
    return out;
  }
  // Eq. 9.19: roots of theta_n (unit group delay at DC), then scaled to -3 dB at 1 rad/s.
  for (const cplx& z : roots(reverse_bessel_coefficients(n))) {
    if (z.imag() < -1e-9) continue;
    out.push_back(std::abs(z.imag()) <= 1e-9 ? cplx(z.real(), 0.0) : z);
  }
  double lo = 0.1, hi = 10.0;  // |H|^2 = 1/2 between them for n <= 8
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (magnitude_sq(out, mid) > 0.5 ? lo : hi) = mid;
  }
  const double w3 = 0.5 * (lo + hi);
  for (cplx& p : out) p /= w3;
  return out;
}

std::vector<FilterSection> filter_sections(FilterResponse r, int order) {
  std::vector<FilterSection> out;
  for (const cplx& p : filter_poles(r, order)) {
    if (p.imag() == 0.0)
      out.push_back({1, -p.real(), 0.5});
    else
      out.push_back({2, std::abs(p), std::abs(p) / (-2.0 * p.real())});  // Eq. 9.20
  }
  std::sort(out.begin(), out.end(), [](const FilterSection& a, const FilterSection& b) {
    if (a.order != b.order) return a.order < b.order;
    return a.q < b.q;
  });
  return out;
}

double filter_magnitude(FilterResponse r, int order, double w) {
  double m = 1.0;
  for (const FilterSection& s : filter_sections(r, order)) {
    const double x = w / s.w0;
    m *= s.order == 1 ? 1.0 / std::sqrt(1.0 + x * x) : 1.0 / std::hypot(1.0 - x * x, x / s.q);
  }
  return m;
}

double filter_group_delay(FilterResponse r, int order, double w) {
  // -d(phase)/dw of each section: 1/(w0 (1 + x^2)) for a real pole; for a pair,
  // (1/(Q w0)) (1 + x^2) / ((1 - x^2)^2 + (x/Q)^2).
  double tau = 0.0;
  for (const FilterSection& s : filter_sections(r, order)) {
    const double x = w / s.w0;
    if (s.order == 1)
      tau += 1.0 / (s.w0 * (1.0 + x * x));
    else
      tau += (1.0 + x * x) / (s.q * s.w0 * ((1.0 - x * x) * (1.0 - x * x) + x * x / (s.q * s.q)));
  }
  return tau;
}

double lsb_rejection_db(int bits) { return 6.02 * bits + 1.76; }

}  // namespace gyrochain
