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
#include <cmath>
#include <cstring>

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
// the loop at its last whole four for its tail. run() goes as far as a limit and resumes there.
struct Group {
  static constexpr int max_g = 4;
  std::array<SecondDifferencePass*, max_g> active{};
  std::array<std::size_t, max_g> next{};  // the index of each active pass's next edge
  std::array<double, 4 * max_g> s{};
  int g = 0;
  std::size_t k = 0;

  explicit Group(std::span<SecondDifferencePass> group) {
    for (SecondDifferencePass& p : group) {
      p.readings.clear();
      active[static_cast<std::size_t>(g++)] = &p;
    }
  }
  // Terms up to `limit` (a multiple of 4); false when every pass of the group is done.
  bool run(const double* x, std::size_t limit) {
    while (g > 0) {
      std::size_t stop = limit;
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
      if (k >= limit) break;
    }
    return g > 0;
  }
};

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

typedef double v8d __attribute__((vector_size(64)));
typedef double v8d_u __attribute__((vector_size(64), aligned(8), may_alias));

// out[t] = (r[0][t], ..., r[7][t]): eight rows of eight values as eight columns.
[[gnu::always_inline]] inline void transpose8(const v8d* r, v8d* out) {
  v8d t[8], u[8];
  for (int i = 0; i < 8; i += 2) {
    t[i] = __builtin_shufflevector(r[i], r[i + 1], 0, 8, 2, 10, 4, 12, 6, 14);
    t[i + 1] = __builtin_shufflevector(r[i], r[i + 1], 1, 9, 3, 11, 5, 13, 7, 15);
  }
  for (int i = 0; i < 8; i += 4) {
    u[i] = __builtin_shufflevector(t[i], t[i + 2], 0, 1, 8, 9, 4, 5, 12, 13);
    u[i + 1] = __builtin_shufflevector(t[i], t[i + 2], 2, 3, 10, 11, 6, 7, 14, 15);
    u[i + 2] = __builtin_shufflevector(t[i + 1], t[i + 3], 0, 1, 8, 9, 4, 5, 12, 13);
    u[i + 3] = __builtin_shufflevector(t[i + 1], t[i + 3], 2, 3, 10, 11, 6, 7, 14, 15);
  }
  // u[0]: column 0 of rows 0-3 and column 4; u[1]: columns 2 and 6; u[2]: 1 and 5; u[3]: 3 and 7.
  out[0] = __builtin_shufflevector(u[0], u[4], 0, 1, 2, 3, 8, 9, 10, 11);
  out[4] = __builtin_shufflevector(u[0], u[4], 4, 5, 6, 7, 12, 13, 14, 15);
  out[2] = __builtin_shufflevector(u[1], u[5], 0, 1, 2, 3, 8, 9, 10, 11);
  out[6] = __builtin_shufflevector(u[1], u[5], 4, 5, 6, 7, 12, 13, 14, 15);
  out[1] = __builtin_shufflevector(u[2], u[6], 0, 1, 2, 3, 8, 9, 10, 11);
  out[5] = __builtin_shufflevector(u[2], u[6], 4, 5, 6, 7, 12, 13, 14, 15);
  out[3] = __builtin_shufflevector(u[3], u[7], 0, 1, 2, 3, 8, 9, 10, 11);
  out[7] = __builtin_shufflevector(u[3], u[7], 4, 5, 6, 7, 12, 13, 14, 15);
}

// R(n)'s steps of eight m side by side, one m in each lane of a vector (Eq. 6.16): lane g at step
// j of its own m[g], p[g] = x + j, for `steps` steps; state holds the lanes' ahead, behind, avar
// and mod (8 each). Every lane does RnSums::step's operations in its order. Eight steps at a time:
// each lane's d for its eight steps from four vector reads, then turned into one vector per step
// (an 8 x 8 transpose), where reading the values one by one into the lanes took twice the
// instructions.
[[gnu::always_inline]] inline void rn_lanes8_of(const double* const* p, const std::size_t* m, std::size_t steps,
                                                double* state) {
  v8d ahead, behind, avar, mod;
  std::memcpy(&ahead, state, sizeof(v8d));
  std::memcpy(&behind, state + 8, sizeof(v8d));
  std::memcpy(&avar, state + 16, sizeof(v8d));
  std::memcpy(&mod, state + 24, sizeof(v8d));
  const auto one = [&](const v8d& v, const v8d& dj) {
    const v8d s = ahead - behind;
    mod += s * s;
    avar += v * v;
    ahead += v;
    behind += dj;
  };
  std::size_t j = 0;
  for (; j + 8 <= steps; j += 8) {
    v8d v[8], dj[8];  // lane g's d(j + t + m) and d(j + t), t < 8
    for (std::size_t g = 0; g < 8; ++g) {
      const double* const r = p[g] + j;
      const std::size_t mg = m[g];
      const v8d x0 = *reinterpret_cast<const v8d_u*>(r), x1 = *reinterpret_cast<const v8d_u*>(r + mg);
      const v8d x2 = *reinterpret_cast<const v8d_u*>(r + 2 * mg), x3 = *reinterpret_cast<const v8d_u*>(r + 3 * mg);
      v[g] = (x3 - 2.0 * x2) + x1;
      dj[g] = (x2 - 2.0 * x1) + x0;
    }
    v8d vt[8], dt[8];
    transpose8(v, vt);
    transpose8(dj, dt);
    for (int t = 0; t < 8; ++t) one(vt[t], dt[t]);
  }
  for (; j < steps; ++j) {
    v8d x0, x1, x2, x3;
    for (std::size_t g = 0; g < 8; ++g) {
      const double* const r = p[g] + j;
      x0[g] = r[0], x1[g] = r[m[g]], x2[g] = r[2 * m[g]], x3[g] = r[3 * m[g]];
    }
    one((x3 - 2.0 * x2) + x1, (x2 - 2.0 * x1) + x0);
  }
  std::memcpy(state, &ahead, sizeof(v8d));
  std::memcpy(state + 8, &behind, sizeof(v8d));
  std::memcpy(state + 16, &avar, sizeof(v8d));
  std::memcpy(state + 24, &mod, sizeof(v8d));
}

#if defined(__x86_64__) && defined(__linux__) && !defined(__clang__)
#define GYROCHAIN_AVX512_CLONES __attribute__((target_clones("avx512f", "avx", "default")))
#else
#define GYROCHAIN_AVX512_CLONES
#endif

// Measured (gyrochain.allan on 2e6 samples, perf): R(n) of an octave grid's 7 m took 17 % of the
// call in two rounds of four lanes; eight lanes take them in one, with fewer operations a step.
GYROCHAIN_AVX512_CLONES void rn_lanes8(const double* const* p, const std::size_t* m, std::size_t steps,
                                       double* state) {
  rn_lanes8_of(p, m, steps, state);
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
      start_sums();
      return false;
    }
    next_lane(0, x0(n2)), next_lane(1, x1(n2)), next_lane(0, x0(n1));
    for (int l = 0; l < 3; ++l) den[l] += a[l] * a[l];
    return true;
  }
  // Phase 1 done (mean holds the three series' sums): the means, then phase 2 from its start.
  void start_sums() {
    const std::size_t n2 = count - 1;
    mean[0] /= static_cast<double>(count + 1), mean[1] /= static_cast<double>(count), mean[2] /= static_cast<double>(n2);
    a[0] = x0(0) - mean[0], a[1] = x1(0) - mean[1], a[2] = x2(0) - mean[2];
    phase = 2;
    i = 1;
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

namespace {

// R(n) of up to eight m in the lanes of a vector (rn_lanes8), all at the same step j: each sweep
// block takes the steps of the block, the reads at j, j + m and j + 2m being those of Eq. 6.2's
// pass at m there. A lane within 8 steps of its end finishes alone; a lane with no m (or done)
// repeats another lane's reads, its sums unused.
struct RnGroup {
  static constexpr std::size_t lanes = 8;
  std::array<RnSums*, lanes> lane{};
  std::array<std::size_t, lanes> at{};  // the index in the output of each lane's m
  std::size_t j = 0;                    // the lanes' next step
  std::array<double, 4 * lanes> state{};  // ahead, behind, avar and mod, one lane each

  RnGroup(std::span<RnSums> sums, std::span<const std::size_t> where) {
    for (std::size_t g = 0; g < sums.size(); ++g) {
      RnSums& r = sums[g];
      r.head();
      lane[g] = &r;
      at[g] = where[g];
      state[g] = r.ahead, state[2 * lanes + g] = r.avar;
    }
  }
  // Steps up to `limit`; false when every lane is done.
  bool run(const double* x, std::size_t limit, std::vector<double>& out) {
    for (;;) {
      for (std::size_t g = 0; g < lanes; ++g)
        if (lane[g] && lane[g]->nm - 1 - j < lanes) {
          RnSums& r = *lane[g];
          r.ahead = state[g], r.behind = state[lanes + g], r.avar = state[2 * lanes + g], r.mod = state[3 * lanes + g];
          out[at[g]] = r.finish(j);
          lane[g] = nullptr;
        }
      std::size_t real = lanes, steps = static_cast<std::size_t>(-1);
      for (std::size_t g = 0; g < lanes; ++g)
        if (lane[g]) real = g, steps = std::min(steps, lane[g]->nm - 1 - j);
      if (real == lanes) return false;
      if (j >= limit) return true;
      steps = std::min(steps, limit - j);
      std::array<const double*, lanes> p{};
      std::array<std::size_t, lanes> m{};
      for (std::size_t g = 0; g < lanes; ++g) {
        p[g] = x + j;
        m[g] = lane[lane[g] ? g : real]->m;
      }
      rn_lanes8(p.data(), m.data(), steps, state.data());
      j += steps;
    }
  }
};

// Eq. 6.2's passes (in groups of four) and R(n) (in groups of eight m) over the sums in blocks, each
// group taking the block in turn.
std::vector<double> sweep(const double* x, std::size_t nx, std::span<SecondDifferencePass> passes,
                          std::span<const std::size_t> rn_ms) {
  std::vector<Group> groups;
  for (std::size_t i = 0; i < passes.size(); i += 4)
    groups.emplace_back(passes.subspan(i, std::min<std::size_t>(4, passes.size() - i)));
  std::vector<double> rn(rn_ms.size(), std::nan(""));
  std::vector<RnSums> sums;
  std::vector<std::size_t> at;  // the index in rn_ms of each of sums
  for (std::size_t i = 0; i < rn_ms.size(); ++i) {
    const std::size_t m = rn_ms[i];
    if (m == 0 || 3 * m > nx - 1) continue;
    RnSums r;
    r.x = x;
    r.m = m;
    r.nd = nx - 2 * m;    // second differences
    r.nm = r.nd - m + 1;  // sums of m of them
    sums.push_back(r);
    at.push_back(i);
  }
  std::vector<RnGroup> rn_groups;
  for (std::size_t i = 0; i < sums.size(); i += RnGroup::lanes) {
    const std::size_t k = std::min<std::size_t>(RnGroup::lanes, sums.size() - i);
    rn_groups.emplace_back(std::span(sums).subspan(i, k), std::span(at).subspan(i, k));
  }
  constexpr std::size_t block = 2048;  // terms: 16 KB of each stream
  for (std::size_t limit = block;; limit += block) {
    bool more = false;
    for (Group& group : groups)
      if (group.g > 0 && group.run(x, limit)) more = true;
    for (RnGroup& group : rn_groups)
      if (group.run(x, limit, rn)) more = true;
    if (!more) break;
  }
  return rn;
}

}  // namespace

// Measured (gyrochain.allan on 2e6 samples, perf): Eq. 6.2's passes and R(n) were a third of the
// call, most of it waiting on memory (the sums are 16 MB): each group of four passes read the
// whole record again, and R(n) read four streams per m (about 330 MB for the 7 m of an octave
// grid). They now take the record together in blocks, one group after the other on each block,
// so the reads at k (and at k + m, k + 2m where groups share an m) come from the cache for all
// but the first; R(n) at m reads x[j + 3m] alone.
void second_difference_passes(const double* x, std::span<SecondDifferencePass> passes) {
  sweep(x, 0, passes, {});
}

std::vector<double> second_difference_passes_and_rn(std::span<const double> cum, std::span<SecondDifferencePass> passes,
                                                    std::span<const std::size_t> rn_ms) {
  return sweep(cum.data(), cum.size(), passes, rn_ms);
}

std::vector<double> measured_rn(std::span<const double> cum, std::span<const std::size_t> ms) {
  return sweep(cum.data(), cum.size(), {}, ms);
}

namespace {

// One of Lag1Heads' m: the three series' sums, the last sum cum[j m] reached and the difference
// before it (x1 at j - 1), each value the one Lag1Run would form.
struct HeadSums {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, c = 0.0, e = 0.0;
  bool started = false;
  // cum[(j + 1) m] is c1: x0(j) = c, x1(j) = c1 - c, and from j = 1, x2(j - 1) = x1(j) - x1(j - 1).
  [[gnu::always_inline]] void next(double c1) {
    s0 += c;
    const double e1 = c1 - c;
    s1 += e1;
    if (started) s2 += e1 - e;
    started = true;
    e = e1;
    c = c1;
  }
  [[gnu::always_inline]] void next_started(double c1) {
    s0 += c;
    const double e1 = c1 - c;
    s1 += e1;
    s2 += e1 - e;
    e = e1;
    c = c1;
  }
};

}  // namespace

// Measured (gyrochain.allan on 2e6 samples, perf): lag1_r1 took 23 % of the call, of which m = 1's
// means (one chain of additions over the whole record) were the longest job; the sums' own loop is
// one chain of additions too, and the means of m = 1, 2 and 4 run beside it at little cost.
void cumulative_sums(const double* y, std::size_t n, double mean, double* cum, Lag1Heads* heads) {
  double acc = 0.0;
  if (n == 0) {
    cum[0] = 0.0;
    return;
  }
  double yk = y[0];
  cum[0] = 0.0;
  if (!heads) {
    for (std::size_t k = 0; k < n; ++k) {
      const double next = k + 1 < n ? y[k + 1] : 0.0;
      acc += yk - mean;
      cum[k + 1] = acc;
      yk = next;
    }
    return;
  }
  HeadSums h1, h2, h4;
  // Step k writes cum[k + 1]; m = 2 and 4 take it when k + 1 is their multiple.
  const auto one = [&](std::size_t k) {
    const double next = k + 1 < n ? y[k + 1] : 0.0;
    acc += yk - mean;
    cum[k + 1] = acc;
    yk = next;
    h1.next(acc);
    if ((k + 1) % 2 == 0) h2.next(acc);
    if ((k + 1) % 4 == 0) h4.next(acc);
  };
  std::size_t k = 0;
  for (; k < 4 && k < n; ++k) one(k);
  // Whole fours, every head started (k + 1 = 4 took m = 4's first value): y[k + 1 .. k + 4] read
  // before cum[k + 1 .. k + 4] is written.
  for (; k + 4 < n; k += 4) {
    const double y1 = y[k + 1], y2 = y[k + 2], y3 = y[k + 3], y4 = y[k + 4];
    const double c1 = acc + (yk - mean);
    const double c2 = c1 + (y1 - mean);
    const double c3 = c2 + (y2 - mean);
    const double c4 = c3 + (y3 - mean);
    cum[k + 1] = c1, cum[k + 2] = c2, cum[k + 3] = c3, cum[k + 4] = c4;
    acc = c4;
    yk = y4;
    h1.next_started(c1), h1.next_started(c2), h1.next_started(c3), h1.next_started(c4);
    h2.next_started(c2), h2.next_started(c4);
    h4.next_started(c4);
  }
  for (; k < n; ++k) one(k);
  // x0 at the last multiple of m (count m <= N), as Lag1Lanes::end_phase adds it.
  h1.s0 += h1.c, h2.s0 += h2.c, h4.s0 += h4.c;
  heads->sums = {{{h1.s0, h1.s1, h1.s2}, {h2.s0, h2.s1, h2.s2}, {h4.s0, h4.s1, h4.s2}}};
  heads->n = n;
}

std::vector<std::array<double, 3>> lag1_r1(std::span<const double> cum, std::span<const std::size_t> ms,
                                           const Lag1Heads* heads) {
  std::vector<std::array<double, 3>> out(ms.size());
  std::vector<Lag1Lanes> jobs(ms.size());
  for (std::size_t k = 0; k < ms.size(); ++k) {
    Lag1Lanes& job = jobs[k];
    job.c = cum.data();
    job.m = ms[k];
    job.count = (cum.size() - 1) / ms[k];
    job.out = k;
    const std::size_t m = ms[k];
    if (heads && heads->n + 1 == cum.size() && (m == 1 || m == 2 || m == 4)) {
      const std::array<double, 3>& s = heads->sums[m == 1 ? 0 : m == 2 ? 1 : 2];
      job.mean[0] = s[0], job.mean[1] = s[1], job.mean[2] = s[2];
      job.start_sums();
    }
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

}  // namespace gyrochain::detail
