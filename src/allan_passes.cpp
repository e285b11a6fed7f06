// The Allan analysis's long passes over the cumulative sums (allan_passes.hpp), for speed.
//
// Measured (gyrochain.allan on 2e6 samples in memory, octaves, perf and CPU clocks, 2026-12-24,
// machine load 10-12 from other sessions): of 63-78 ms of CPU, Eq. 6.2's 20 passes took 34 % and
// R(n)'s 7 passes 22 %. Eq. 6.2's four accumulators are one 4-wide vector (AVX where the CPU has
// it, picked at load time; two SSE2 halves otherwise, the same operations on each lane), and a
// single vector's additions wait on each other, so up to four m run in one loop: four chains of
// additions instead of one, and x[k] read once for all of them. R(n)'s four running sums are
// chains of scalar additions; four m side by side overlap them. Neither changes any sum's order.
#include "allan_passes.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <system_error>
#include <string>
#include <thread>

#include "gyrochain/allan.hpp"
#include "gyrochain/error.hpp"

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

// identify_noise's three lag-1 series at one m, one in each of three lanes (Eq. 6.14): the angle
// decimated by m, differenced 0, 1 and 2 times (count + 1, count and count - 1 values). Each lane
// does Lag1's operations in its order: the mean (phase 1, with two values past the common run
// on lanes 0 and 1), then the lag-1 sums about it (phase 2, the same).
struct Lag1Lanes {
  const double* c = nullptr;
  std::size_t m = 0, count = 0;
  std::size_t out = 0;  // the index of the result
  int phase = 1;        // 1 the means, 2 the lag-1 sums
  std::size_t i = 0;    // the next index of the common run, which ends at count - 1
  // At 8-byte alignment: a std::vector of these is not always 32-byte aligned.
  v4d_u mean{}, num{}, den{}, a{};

  double x0(std::size_t k) const { return c[k * m]; }
  double x1(std::size_t k) const { return c[(k + 1) * m] - c[k * m]; }
  double x2(std::size_t k) const { return (c[(k + 2) * m] - c[(k + 1) * m]) - (c[(k + 1) * m] - c[k * m]); }
  void next_lane(int l, double v) {  // Lag1::next on one lane
    den[l] += a[l] * a[l];
    const double b = v - mean[l];
    num[l] += a[l] * b;
    a[l] = b;
  }
  // Past the common run: phase 1's last values and Lag1::start, or phase 2's and Lag1::finish.
  // Returns true when the series are done.
  bool end_phase() {
    const std::size_t n2 = count - 1, n1 = count;
    if (phase == 1) {
      mean[0] += x0(n2), mean[1] += x1(n2), mean[0] += x0(n1);
      mean[0] /= static_cast<double>(count + 1), mean[1] /= static_cast<double>(count), mean[2] /= static_cast<double>(n2);
      a[0] = x0(0) - mean[0], a[1] = x1(0) - mean[1], a[2] = x2(0) - mean[2];
      phase = 2;
      i = 1;
      return false;
    }
    next_lane(0, x0(n2)), next_lane(1, x1(n2)), next_lane(0, x0(n1));
    for (int l = 0; l < 3; ++l) den[l] += a[l] * a[l];
    return true;
  }
  std::array<double, 3> r1() const {
    std::array<double, 3> r{};
    for (int l = 0; l < 3; ++l) r[static_cast<std::size_t>(l)] = den[l] > 0.0 ? num[l] / den[l] : std::nan("");
    return r;
  }
};

// A job's sums in registers for a run of steps (the jobs are reached through pointers, and the
// compiler kept their sums in memory, storing them at every step).
struct Lag1Run {
  const double* c;
  std::size_t m, i;
  v4d mean, num, den, a;
  // The angle at the step's k and k + 1 and their difference, carried from step to step (the same
  // subtraction of the same values as x1(k) would do): one read of the sums a step.
  double p0, p1, e;
  explicit Lag1Run(const Lag1Lanes& j)
      : c(j.c), m(j.m), i(j.i), mean(j.mean), num(j.num), den(j.den), a(j.a), p0(c[i * m]), p1(c[(i + 1) * m]),
        e(p1 - p0) {}
  void store(Lag1Lanes& j) const { j.mean = mean, j.num = num, j.den = den, j.a = a; }
  template <int P>
  [[gnu::always_inline]] void step(std::size_t t) {
    // z(k) = (x0(k), x1(k), x2(k)) at k = i + t: c[k m], c[(k + 1) m] - c[k m] and
    // (c[(k + 2) m] - c[(k + 1) m]) - (c[(k + 1) m] - c[k m]).
    const double p2 = c[(i + t + 2) * m], f = p2 - p1;
    const v4d v = {p0, e, f - e, 0.0};
    p0 = p1, p1 = p2, e = f;
    if constexpr (P == 1) {
      mean += v;
    } else {
      den += a * a;
      const v4d b = v - mean;
      num += a * b;
      a = b;
    }
  }
};

// `steps` steps of two jobs side by side (B null: one), job A in phase PA, B in PB: two chains of
// additions in flight where one would wait on its own.
template <int PA, int PB>
[[gnu::always_inline]] inline void lag1_steps_of(Lag1Lanes& A, Lag1Lanes* B, std::size_t steps) {
  Lag1Run ra(A), rb(B ? *B : A);
  for (std::size_t t = 0; t < steps; ++t) {
    ra.step<PA>(t);
    if constexpr (PB != 0) rb.step<PB>(t);
  }
  ra.store(A);
  if (PB != 0) rb.store(*B);
}

GYROCHAIN_AVX_CLONES void lag1_steps(Lag1Lanes& A, Lag1Lanes* B, std::size_t steps) {
  const int pb = B ? B->phase : 0;
  if (A.phase == 1) {
    if (pb == 0) lag1_steps_of<1, 0>(A, B, steps);
    else if (pb == 1) lag1_steps_of<1, 1>(A, B, steps);
    else lag1_steps_of<1, 2>(A, B, steps);
  } else {
    if (pb == 0) lag1_steps_of<2, 0>(A, B, steps);
    else if (pb == 1) lag1_steps_of<2, 1>(A, B, steps);
    else lag1_steps_of<2, 2>(A, B, steps);
  }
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
  std::vector<std::array<double, 3>> out(ms.size());
  std::vector<Lag1Lanes> jobs(ms.size());
  for (std::size_t k = 0; k < ms.size(); ++k) {
    jobs[k].c = cum.data();
    jobs[k].m = ms[k];
    jobs[k].count = (cum.size() - 1) / ms[k];
    jobs[k].out = k;
  }
  // Two slots, each taking the next job when its own is done.
  std::array<Lag1Lanes*, 2> slot{};
  std::size_t next = 0;
  for (;;) {
    for (Lag1Lanes*& s : slot)
      if (!s && next < jobs.size()) s = &jobs[next++];
    if (!slot[0] && slot[1]) std::swap(slot[0], slot[1]);
    if (!slot[0]) break;
    std::size_t steps = slot[0]->count - 1 - slot[0]->i;
    if (slot[1]) steps = std::min(steps, slot[1]->count - 1 - slot[1]->i);
    lag1_steps(*slot[0], slot[1], steps);
    for (Lag1Lanes*& s : slot)
      if (s && (s->i += steps) == s->count - 1 && s->end_phase()) {
        out[s->out] = s->r1();
        s = nullptr;
      }
  }
  return out;
}

// The independent passes of every tau on two threads (run_tau_passes). Measured on 2e6 samples in
// memory, octaves (docs/performance-notes.md, the Allan section): the lag-1 sums, R(n) and Eq.
// 6.2's passes were each about a sixth of the call and bound by the adders' latency, not by memory,
// so a second core takes half of them. The tasks, longest first, go to whichever thread is free:
// the lag-1 sums at the first m (one chain of additions over the whole record, the longest single
// task), R(n) four m at a time, the other lag-1 sums, then Eq. 6.2's passes four at a time.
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
