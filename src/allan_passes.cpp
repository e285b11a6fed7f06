// The Allan analysis's long passes over the cumulative sums (allan_passes.hpp), for speed.
//
// Measured (gyrochain.allan on 2e6 samples in memory, octaves, perf and CPU clocks, 2026-12-24,
// machine load 10-12 from other sessions): of 63-78 ms of CPU, Eq. 6.2's 20 passes took 34 % and
// R(n)'s 7 passes 22 %. Eq. 6.2's four accumulators are one 4-wide vector (AVX where the CPU has
// it, picked at load time; two SSE2 halves otherwise, the same operations on each lane), and a
// single vector's additions wait on each other, so up to four m run in one loop: four chains of
// additions instead of one, and x[k] read once for all of them. R(n)'s four running sums are
// chains of scalar additions; four m side by side overlap them. Neither changes any sum's order.
// The lag-1 sums (2026-12-25) were one chain per sum, 7.7 of 23.8 ms of a serial call; in four
// lanes each, read from consecutive values, in one sweep of every m, 4.7 ms (the lanes are their
// order now, a round-off of the one-chain sums: docs/performance-notes.md).
#include "allan_passes.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <memory>
#include <system_error>
#include <string>
#include <thread>

#include "gyrochain/allan.hpp"
#include "gyrochain/error.hpp"
#include "huge_pages.hpp"

namespace gyrochain::detail {

namespace {

typedef double v4d __attribute__((vector_size(32)));
// The same, read from any 8-byte-aligned address.
typedef double v4d_u __attribute__((vector_size(32), aligned(8), may_alias));

// Eq. 6.2's terms k, k + 1, ... up to end (in whole fours) of G passes side by side, pass g at
// m[g] into its accumulators s[4g .. 4g + 3] (term k into s[4g + k % 4]). Returns the k reached.
template <int G>
[[gnu::always_inline]] inline std::size_t fours_of(const double* x, const std::size_t* m, std::size_t k,
                                                   std::size_t end, double* s) {
  v4d acc[G];
  for (int g = 0; g < G; ++g) std::memcpy(&acc[g], s + 4 * g, sizeof(v4d));
  for (; k + 4 <= end; k += 4) {
    const v4d c = *reinterpret_cast<const v4d_u*>(x + k);
    for (int g = 0; g < G; ++g) {
      // (x[k + 2m] - 2 x[k + m]) + x[k], as the scalar definition groups it.
      const v4d d = (*reinterpret_cast<const v4d_u*>(x + k + 2 * m[g]) - 2.0 * *reinterpret_cast<const v4d_u*>(x + k + m[g])) + c;
      acc[g] += d * d;
    }
  }
  for (int g = 0; g < G; ++g) std::memcpy(s + 4 * g, &acc[g], sizeof(v4d));
  return k;
}

#if defined(__x86_64__) && defined(__linux__) && !defined(__clang__)
#define GYROCHAIN_AVX_CLONES __attribute__((target_clones("avx", "default")))
#else
#define GYROCHAIN_AVX_CLONES
#endif

GYROCHAIN_AVX_CLONES std::size_t fours(const double* x, const std::size_t* m, int g, std::size_t k, std::size_t end,
                                       double* s) {
  switch (g) {
    case 1: return fours_of<1>(x, m, k, end, s);
    case 2: return fours_of<2>(x, m, k, end, s);
    case 3: return fours_of<3>(x, m, k, end, s);
    default: return fours_of<4>(x, m, k, end, s);
  }
}

double total_of(const double* s) { return s[0] + s[1] + s[2] + s[3]; }

// Up to four passes in one loop, from k = 0: each stops at its edges for a reading, and leaves
// the loop at its last whole four for its tail.
void run_group(const double* x, std::span<SecondDifferencePass> group) {
  constexpr int max_g = 4;
  std::array<SecondDifferencePass*, max_g> active{};
  std::array<std::size_t, max_g> next{};  // the index of each active pass's next edge
  std::array<double, 4 * max_g> s{};
  int g = 0;
  for (SecondDifferencePass& p : group) {
    p.readings.clear();
    active[static_cast<std::size_t>(g++)] = &p;
  }
  std::size_t k = 0;
  while (g > 0) {
    std::size_t stop = static_cast<std::size_t>(-1);
    std::array<std::size_t, max_g> m{};
    for (int i = 0; i < g; ++i) {
      const SecondDifferencePass& p = *active[static_cast<std::size_t>(i)];
      const std::size_t at = next[static_cast<std::size_t>(i)];
      stop = std::min(stop, at < p.edges.size() ? p.edges[at] : p.terms / 4 * 4);
      m[static_cast<std::size_t>(i)] = p.m;
    }
    k = fours(x, m.data(), g, k, stop, s.data());
    for (int i = 0; i < g;) {
      const auto u = static_cast<std::size_t>(i);
      SecondDifferencePass& p = *active[u];
      double* const si = s.data() + 4 * u;
      while (next[u] < p.edges.size() && p.edges[next[u]] == k) {
        p.readings.push_back(total_of(si));
        ++next[u];
      }
      if (next[u] < p.edges.size() || k < p.terms / 4 * 4) {
        ++i;
        continue;
      }
      // Past its last whole four: the tail into s0, then the total; the pass leaves the group.
      for (std::size_t t = k; t < p.terms; ++t) {
        const double d = x[t + 2 * p.m] - 2.0 * x[t + p.m] + x[t];
        si[0] += d * d;
      }
      p.total = total_of(si);
      for (int j = i; j + 1 < g; ++j) {
        const auto v = static_cast<std::size_t>(j);
        active[v] = active[v + 1];
        next[v] = next[v + 1];
        std::copy(s.begin() + 4 * (j + 1), s.begin() + 4 * (j + 2), s.begin() + 4 * j);
      }
      --g;
    }
  }
}

// R(n)'s running sums at one m (Eq. 6.16): the d_i = x[i + 2m] - 2 x[i + m] + x[i], their squares
// (avar), the prefix sums of the d_i m terms ahead (ahead) and at j (behind), and the squares of
// their differences, the sums of m consecutive d_i (mod).
struct RnSums {
  const double* x = nullptr;
  std::size_t m = 0, nd = 0, nm = 0;
  double avar = 0.0, ahead = 0.0, behind = 0.0, mod = 0.0;
  double d(std::size_t i) const { return x[i + 2 * m] - 2.0 * x[i + m] + x[i]; }
  void head() {
    for (std::size_t i = 0; i < m; ++i) {
      const double v = d(i);
      avar += v * v;
      ahead += v;
    }
  }
  // Step j, not the last (j + 1 < nm).
  [[gnu::always_inline]] void step(std::size_t j) {
    const double s = ahead - behind;
    mod += s * s;
    const double v = d(j + m);
    avar += v * v;
    ahead += v;
    behind += d(j);
  }
  double finish(std::size_t from) {
    for (std::size_t j = from;; ++j) {
      if (j + 1 == nm) {
        const double s = ahead - behind;
        mod += s * s;
        break;
      }
      step(j);
    }
    const double a = avar / static_cast<double>(nd), md_ = mod / static_cast<double>(nm), mm = static_cast<double>(m);
    return a > 0.0 ? md_ / (mm * mm * a) : std::nan("");
  }
};

// out[t] = (r0[t], r1[t], r2[t], r3[t]) for t < 4: four rows of four values as four columns.
[[gnu::always_inline]] inline void transpose(const double* r0, const double* r1, const double* r2, const double* r3,
                                             v4d* out) {
  const v4d a = *reinterpret_cast<const v4d_u*>(r0), b = *reinterpret_cast<const v4d_u*>(r1);
  const v4d c = *reinterpret_cast<const v4d_u*>(r2), d = *reinterpret_cast<const v4d_u*>(r3);
  const v4d ab0 = __builtin_shufflevector(a, b, 0, 4, 2, 6), ab1 = __builtin_shufflevector(a, b, 1, 5, 3, 7);
  const v4d cd0 = __builtin_shufflevector(c, d, 0, 4, 2, 6), cd1 = __builtin_shufflevector(c, d, 1, 5, 3, 7);
  out[0] = __builtin_shufflevector(ab0, cd0, 0, 1, 4, 5);
  out[1] = __builtin_shufflevector(ab1, cd1, 0, 1, 4, 5);
  out[2] = __builtin_shufflevector(ab0, cd0, 2, 3, 6, 7);
  out[3] = __builtin_shufflevector(ab1, cd1, 2, 3, 6, 7);
}

// R(n)'s steps of four m side by side, one m in each lane of a vector (Eq. 6.16): lane g at step
// j of its own m[g], p[g] = x + j, for `steps` steps; state holds the lanes' ahead, behind, avar
// and mod (4 each). Every lane does RnSums::step's operations in its order.
[[gnu::always_inline]] inline void rn_lanes_of(const double* const* p, const std::size_t* m, std::size_t steps,
                                               double* state) {
  v4d ahead, behind, avar, mod;
  std::memcpy(&ahead, state, sizeof(v4d));
  std::memcpy(&behind, state + 4, sizeof(v4d));
  std::memcpy(&avar, state + 8, sizeof(v4d));
  std::memcpy(&mod, state + 12, sizeof(v4d));
  const double *p0 = p[0], *p1 = p[1], *p2 = p[2], *p3 = p[3];
  const std::size_t m0 = m[0], m1 = m[1], m2 = m[2], m3 = m[3];
  // Step j on d(j + m) = (x[j + 3m] - 2 x[j + 2m]) + x[j + m] and d(j) = (x[j + 2m] - 2 x[j + m]) + x[j]
  // in each lane.
  const auto one = [&](const v4d& v, const v4d& dj) {
    const v4d s = ahead - behind;
    mod += s * s;
    avar += v * v;
    ahead += v;
    behind += dj;
  };
  // Four steps at a time: each lane's d for its four steps from four vector reads, then turned
  // into one vector per step (a 4 x 4 transpose), where reading the values one by one into the
  // lanes took twice the instructions. The same operations on each value as one at a time.
  std::size_t j = 0;
  const double* const q[4] = {p0, p1, p2, p3};
  const std::size_t mq[4] = {m0, m1, m2, m3};
  for (; j + 4 <= steps; j += 4) {
    double v[4][4], dj[4][4];  // lane g's d(j + t + m) and d(j + t), t < 4
    for (std::size_t g = 0; g < 4; ++g) {
      const double* const r = q[g] + j;
      const std::size_t mg = mq[g];
      const v4d x0 = *reinterpret_cast<const v4d_u*>(r), x1 = *reinterpret_cast<const v4d_u*>(r + mg);
      const v4d x2 = *reinterpret_cast<const v4d_u*>(r + 2 * mg), x3 = *reinterpret_cast<const v4d_u*>(r + 3 * mg);
      const v4d vg = (x3 - 2.0 * x2) + x1, dg = (x2 - 2.0 * x1) + x0;
      std::memcpy(v[g], &vg, sizeof vg);
      std::memcpy(dj[g], &dg, sizeof dg);
    }
    v4d vt[4], dt[4];
    transpose(v[0], v[1], v[2], v[3], vt);
    transpose(dj[0], dj[1], dj[2], dj[3], dt);
    for (int t = 0; t < 4; ++t) one(vt[t], dt[t]);
  }
  for (; j < steps; ++j) {
    const v4d x0{p0[j], p1[j], p2[j], p3[j]}, x1{p0[j + m0], p1[j + m1], p2[j + m2], p3[j + m3]};
    const v4d x2{p0[j + 2 * m0], p1[j + 2 * m1], p2[j + 2 * m2], p3[j + 2 * m3]};
    const v4d x3{p0[j + 3 * m0], p1[j + 3 * m1], p2[j + 3 * m2], p3[j + 3 * m3]};
    one((x3 - 2.0 * x2) + x1, (x2 - 2.0 * x1) + x0);
  }
  std::memcpy(state, &ahead, sizeof(v4d));
  std::memcpy(state + 4, &behind, sizeof(v4d));
  std::memcpy(state + 8, &avar, sizeof(v4d));
  std::memcpy(state + 12, &mod, sizeof(v4d));
}

GYROCHAIN_AVX_CLONES void rn_lanes(const double* const* p, const std::size_t* m, std::size_t steps, double* state) {
  rn_lanes_of(p, m, steps, state);
}

// identify_noise's lag-1 sums at one m (Eq. 6.14), on the angle decimated by m, z[k] = cum[k m]
// for k < L = count + 1, differenced 0, 1 and 2 times (L, L - 1 and L - 2 values, the values an
// array's differences would hold: z[k + 1] - z[k] and (z[k + 2] - z[k + 1]) - (z[k + 1] - z[k])).
// Each of the nine sums (three means, three sums of squares about them, three lag-1 products)
// runs in four lanes: term k to lane k % 4 over the whole fours of a run the three series share,
// every later term to lane 0 in order, and the total is ((l0 + l1) + l2) + l3 (lag1_r1's order,
// allan_passes.hpp). Lanes of their own, not one chain per sum: one chain's additions wait on each
// other, and the sums of m = 1 over the whole record were the analysis's longest pass.

double lanes_total(const v4d_u& s) { return ((s[0] + s[1]) + s[2]) + s[3]; }

// One m's nine sums. z points at the decimated value of index `from`: z[i] = cum[(from + i) m].
struct Lag1Sums {
  std::size_t m = 0, L = 0, run1 = 0, run2 = 0, next = 0;  // next: the first index not yet summed
  // At 8-byte alignment: a std::vector of these is not always 32-byte aligned.
  v4d_u a0{}, a1{}, a2{}, den0{}, den1{}, den2{}, num0{}, num1{}, num2{};
  double mean0 = 0.0, mean1 = 0.0, mean2 = 0.0;
};

// The means' terms of `count` (a multiple of 4) indices of the common run, reading z to count + 1.
GYROCHAIN_AVX_CLONES void lag1_means(Lag1Sums& q, const double* z, std::size_t count) {
  v4d a0 = q.a0, a1 = q.a1, a2 = q.a2;
  for (std::size_t k = 0; k < count; k += 4) {
    const v4d z0 = *reinterpret_cast<const v4d_u*>(z + k), z1 = *reinterpret_cast<const v4d_u*>(z + k + 1);
    const v4d z2 = *reinterpret_cast<const v4d_u*>(z + k + 2);
    const v4d d0 = z1 - z0, d1 = z2 - z1;
    a0 += z0;
    a1 += d0;
    a2 += d1 - d0;
  }
  q.a0 = a0, q.a1 = a1, q.a2 = a2;
}

// The sums about the means, u_k = s_k - mean: of u_k^2 and u_k u_{k+1} (reading z to count + 2).
GYROCHAIN_AVX_CLONES void lag1_products(Lag1Sums& q, const double* z, std::size_t count) {
  v4d den0 = q.den0, den1 = q.den1, den2 = q.den2, num0 = q.num0, num1 = q.num1, num2 = q.num2;
  const double mean0 = q.mean0, mean1 = q.mean1, mean2 = q.mean2;
  for (std::size_t k = 0; k < count; k += 4) {
    const v4d z0 = *reinterpret_cast<const v4d_u*>(z + k), z1 = *reinterpret_cast<const v4d_u*>(z + k + 1);
    const v4d z2 = *reinterpret_cast<const v4d_u*>(z + k + 2), z3 = *reinterpret_cast<const v4d_u*>(z + k + 3);
    const v4d d0 = z1 - z0, d1 = z2 - z1, d2 = z3 - z2;
    const v4d u0 = z0 - mean0, u0n = z1 - mean0;
    const v4d u1 = d0 - mean1, u1n = d1 - mean1;
    const v4d u2 = (d1 - d0) - mean2, u2n = (d2 - d1) - mean2;
    den0 += u0 * u0;
    num0 += u0 * u0n;
    den1 += u1 * u1;
    num1 += u1 * u1n;
    den2 += u2 * u2;
    num2 += u2 * u2n;
  }
  q.den0 = den0, q.den1 = den1, q.den2 = den2, q.num0 = num0, q.num1 = num1, q.num2 = num2;
}

}  // namespace

void second_difference_passes(const double* x, std::span<SecondDifferencePass> passes) {
  for (std::size_t i = 0; i < passes.size(); i += 4) run_group(x, passes.subspan(i, std::min<std::size_t>(4, passes.size() - i)));
}

std::vector<double> measured_rn(std::span<const double> cum, std::span<const std::size_t> ms) {
  const std::size_t nx = cum.size();
  std::vector<double> out(ms.size(), std::nan(""));
  std::vector<RnSums> sums;
  std::vector<std::size_t> at;  // the index in ms of each of sums
  for (std::size_t i = 0; i < ms.size(); ++i) {
    const std::size_t m = ms[i];
    if (m == 0 || 3 * m > nx - 1) continue;
    RnSums r;
    r.x = cum.data();
    r.m = m;
    r.nd = nx - 2 * m;    // second differences
    r.nm = r.nd - m + 1;  // sums of m of them
    sums.push_back(r);
    at.push_back(i);
  }
  // Four lanes, each running one m from its head to its last steps: a lane whose m is near its
  // end takes the next m; a lane with none left repeats another lane's reads (its sums unused).
  constexpr std::size_t lanes = 4;
  std::array<RnSums*, lanes> lane{};
  std::array<std::size_t, lanes> j{};  // each lane's next step
  std::array<double, 4 * lanes> state{};
  std::size_t next = 0;
  const auto take = [&](std::size_t g) {
    lane[g] = nullptr;
    if (next == sums.size()) return;
    RnSums& r = sums[next++];
    r.head();
    lane[g] = &r;
    j[g] = 0;
    for (int q = 0; q < 4; ++q) state[4 * static_cast<std::size_t>(q) + g] = 0.0;
    state[g] = r.ahead, state[8 + g] = r.avar;
  };
  for (std::size_t g = 0; g < lanes; ++g) take(g);
  for (;;) {
    // A lane with fewer than 4 steps to go finishes alone; the next m takes its place.
    for (std::size_t g = 0; g < lanes; ++g)
      while (lane[g] && lane[g]->nm - 1 - j[g] < 4) {
        RnSums& r = *lane[g];
        r.ahead = state[g], r.behind = state[4 + g], r.avar = state[8 + g], r.mod = state[12 + g];
        out[at[static_cast<std::size_t>(&r - sums.data())]] = r.finish(j[g]);
        take(g);
      }
    std::size_t real = lanes, steps = static_cast<std::size_t>(-1);
    for (std::size_t g = 0; g < lanes; ++g)
      if (lane[g]) real = g, steps = std::min(steps, lane[g]->nm - 1 - j[g]);
    if (real == lanes) break;
    std::array<const double*, lanes> p{};
    std::array<std::size_t, lanes> m{};
    for (std::size_t g = 0; g < lanes; ++g) {
      const std::size_t h = lane[g] ? g : real;
      p[g] = cum.data() + j[h];
      m[g] = lane[h]->m;
    }
    rn_lanes(p.data(), m.data(), steps, state.data());
    for (std::size_t g = 0; g < lanes; ++g) j[g] += steps;
  }
  return out;
}

std::vector<std::array<double, 3>> lag1_r1(std::span<const double> cum, std::span<const std::size_t> ms) {
  const std::size_t n = cum.size() - 1;
  std::vector<Lag1Sums> qs(ms.size());
  for (std::size_t i = 0; i < ms.size(); ++i) {
    const std::size_t m = ms[i];
    if (m == 0 || n / m < 3) throw InputError("m", "the lag-1 sums need floor(N/m) >= 3, got m = " + std::to_string(m));
    Lag1Sums& q = qs[i];
    q.m = m, q.L = n / m + 1, q.run1 = (q.L - 2) / 4 * 4, q.run2 = (q.L - 3) / 4 * 4;
  }
  const double* const c = cum.data();
  // Both passes sweep the sums once in blocks of lag1_sweep samples, each m taking the decimated
  // values that fall in the block (read into buf where m > 1, so that the vector reads are of
  // consecutive values): the block is in cache for every m, where one m after another read the
  // record once each, and the long strides missed it.
  constexpr std::size_t lag1_sweep = std::size_t{1} << 14;
  std::vector<double> buf(lag1_sweep + 16);
  const auto sweep = [&](bool products) {
    for (Lag1Sums& q : qs) q.next = 0;
    for (std::size_t b = lag1_sweep;; b += lag1_sweep) {
      bool more = false;
      for (Lag1Sums& q : qs) {
        const std::size_t run = products ? q.run2 : q.run1, reach = products ? 3 : 2;  // values read past `count`
        const std::size_t to = std::min(run, std::max(q.next, b / q.m / 4 * 4));
        if (to > q.next) {
          const std::size_t count = to - q.next;
          const double* z = c + q.next;
          if (q.m > 1) {
            for (std::size_t i = 0; i < count + reach; ++i) buf[i] = c[(q.next + i) * q.m];
            z = buf.data();
          }
          if (products) lag1_products(q, z, count);
          else lag1_means(q, z, count);
          q.next = to;
        }
        more = more || q.next < run;
      }
      if (!more) break;
    }
  };
  sweep(false);
  for (Lag1Sums& q : qs) {
    // The terms past the common run into lane 0, in order.
    const auto z = [&](std::size_t k) { return c[k * q.m]; };
    const auto s1 = [&](std::size_t k) { return z(k + 1) - z(k); };
    const auto s2 = [&](std::size_t k) { return (z(k + 2) - z(k + 1)) - (z(k + 1) - z(k)); };
    for (std::size_t k = q.run1; k < q.L; ++k) q.a0[0] += z(k);
    for (std::size_t k = q.run1; k < q.L - 1; ++k) q.a1[0] += s1(k);
    for (std::size_t k = q.run1; k < q.L - 2; ++k) q.a2[0] += s2(k);
    q.mean0 = lanes_total(q.a0) / static_cast<double>(q.L);
    q.mean1 = lanes_total(q.a1) / static_cast<double>(q.L - 1);
    q.mean2 = lanes_total(q.a2) / static_cast<double>(q.L - 2);
  }
  sweep(true);
  std::vector<std::array<double, 3>> out(ms.size());
  for (std::size_t i = 0; i < qs.size(); ++i) {
    Lag1Sums& q = qs[i];
    const auto z = [&](std::size_t k) { return c[k * q.m]; };
    const auto tail = [&](v4d_u& den, v4d_u& num, std::size_t len, auto u) {
      for (std::size_t k = q.run2; k < len; ++k) {
        den[0] += u(k) * u(k);
        if (k + 1 < len) num[0] += u(k) * u(k + 1);
      }
    };
    tail(q.den0, q.num0, q.L, [&](std::size_t k) { return z(k) - q.mean0; });
    tail(q.den1, q.num1, q.L - 1, [&](std::size_t k) { return (z(k + 1) - z(k)) - q.mean1; });
    tail(q.den2, q.num2, q.L - 2, [&](std::size_t k) { return ((z(k + 2) - z(k + 1)) - (z(k + 1) - z(k))) - q.mean2; });
    const auto r1 = [](const v4d_u& num, const v4d_u& den) {
      const double d = lanes_total(den);
      return d > 0.0 ? lanes_total(num) / d : std::nan("");
    };
    out[i] = {r1(q.num0, q.den0), r1(q.num1, q.den1), r1(q.num2, q.den2)};
  }
  return out;
}

// The independent passes of every tau on two threads (run_tau_passes). Measured on 2e6 samples in
// memory, octaves (docs/performance-notes.md, the Allan section): the lag-1 sums, R(n) and Eq.
// 6.2's passes were each about a sixth of the call and bound by the adders' latency, not by memory,
// so a second core takes half of them. The tasks, longest first, go to whichever thread is free:
// the lag-1 sums at the first m (a sweep of the whole record, the longest single task), R(n) four
// m at a time, the other lag-1 sums, then Eq. 6.2's passes four at a time.
void run_tau_passes(std::span<const double> cum, TauPasses& t, unsigned threads) {
  if (threads <= 1) {
    second_difference_passes(cum.data(), t.passes);
    t.lag1 = lag1_r1(cum, t.lag1_m);
    t.rn = measured_rn(cum, t.rn_m);
    return;
  }
  t.lag1.assign(t.lag1_m.size(), {});
  t.rn.assign(t.rn_m.size(), 0.0);
  std::vector<std::function<void()>> tasks;
  const auto lag1_task = [&](std::size_t from, std::size_t count) {
    tasks.emplace_back([&t, cum, from, count] {
      const auto r = lag1_r1(cum, t.lag1_m.subspan(from, count));
      std::copy(r.begin(), r.end(), t.lag1.begin() + static_cast<std::ptrdiff_t>(from));
    });
  };
  if (!t.lag1_m.empty()) lag1_task(0, 1);
  for (std::size_t i = 0; i < t.rn_m.size(); i += 4)
    tasks.emplace_back([&t, cum, i] {
      const auto r = measured_rn(cum, t.rn_m.subspan(i, std::min<std::size_t>(4, t.rn_m.size() - i)));
      std::copy(r.begin(), r.end(), t.rn.begin() + static_cast<std::ptrdiff_t>(i));
    });
  if (t.lag1_m.size() > 1) lag1_task(1, t.lag1_m.size() - 1);
  for (std::size_t i = 0; i < t.passes.size(); i += 4)
    tasks.emplace_back([&t, cum, i] { run_group(cum.data(), t.passes.subspan(i, std::min<std::size_t>(4, t.passes.size() - i))); });

  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::atomic_flag error_set = ATOMIC_FLAG_INIT;
  const auto work = [&] {
    for (std::size_t i; !stop && (i = next.fetch_add(1)) < tasks.size();) {
      try {
        tasks[i]();
      } catch (...) {
        if (!error_set.test_and_set()) error = std::current_exception();
        stop = true;
      }
    }
  };
  // Where no thread can be started (a build without threads, the WebAssembly page), the calling
  // thread takes every task: the results do not depend on who ran them.
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < threads && k < tasks.size(); ++k) {
    try {
      pool.emplace_back(work);
    } catch (const std::system_error&) {
      break;
    }
  }
  work();
  for (std::thread& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace gyrochain::detail

namespace gyrochain {

unsigned allan_default_threads(std::size_t samples) {
  if (samples + 1 < (std::size_t{1} << 18)) return 1;
  return std::thread::hardware_concurrency() >= 2 ? 2 : 1;
}

}  // namespace gyrochain
