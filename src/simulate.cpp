// Time simulation driver: input generation with the sensor non-idealities, the Boost.Odeint path,
// clipping, ADC, readings and the CSV writers (the Odeint path is in simulate_odeint.cpp).
#include "gyrochain/simulate.hpp"
#include "gyrochain/numfmt.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "gyrochain/error.hpp"
#include "gyrochain/transfer.hpp"
#include "gyrochain/units.hpp"
#include "simulate_odeint.hpp"

namespace gyrochain {

const char* to_string(Integrator method) { return method == Integrator::exact ? "exact" : "odeint"; }

void Effects::disable_random() {
  white_noise = false;
  bias_instability = false;
  rate_random_walk = false;
  table_jitter = false;
}

namespace {

// Standard normal deviates by the Box-Muller transform on 53-bit uniforms from std::mt19937_64:
// the same seed gives the same numbers on every platform (std::normal_distribution's algorithm
// is implementation-defined).
class Normal {
 public:
  explicit Normal(std::uint64_t seed, std::uint64_t stream) {
    std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                      static_cast<std::uint32_t>(stream)};
    gen_.seed(seq);
  }
  double operator()() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    double u1;
    do u1 = uniform(); while (u1 == 0.0);
    const double u2 = uniform();
    const double rad = std::sqrt(-2.0 * std::log(u1));
    const double ang = two_pi * u2;
    spare_ = rad * std::sin(ang);
    have_spare_ = true;
    return rad * std::cos(ang);
  }

 private:
  double uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }
  std::mt19937_64 gen_;
  double spare_ = 0.0;
  bool have_spare_ = false;
};

// First-order Gauss-Markov process of rms sigma and correlation time tau, sampled exactly.
class GaussMarkov {
 public:
  GaussMarkov(double sigma, double tau_s, double h_s, Normal normal)
      : a_(std::exp(-h_s / tau_s)), q_(sigma * std::sqrt(-std::expm1(-2.0 * h_s / tau_s))), normal_(normal) {
    x_ = sigma * normal_();  // start in the stationary distribution
  }
  double next() {
    const double v = x_;
    x_ = a_ * x_ + q_ * normal_();
    return v;
  }

 private:
  double a_, q_, x_ = 0.0;
  Normal normal_;
};

// ADEV peak of a Gauss-Markov process of unit rms (at tau = 1.89 T), Eq. 4.8.
constexpr double gauss_markov_adev_peak = 0.61736;

// Shortest round-trip text (numfmt.hpp, Dragonbox rather than std::to_chars, for speed).
void append_number(std::string& out, double v) { append_shortest(out, v); }

void append_integer(std::string& out, long long v) {
  std::array<char, 24> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), res.ptr);
}

}  // namespace

Eigen::MatrixXd simulate_state_space(const StateSpace& ss, const std::vector<double>& r, double fs,
                                     Integrator method, std::string* stepper) {
  if (!(fs > 0.0) || !std::isfinite(fs)) throw InputError("sample rate must be > 0 Hz");
  if (method == Integrator::exact) {
    if (stepper) *stepper = "foh_exact";
    return detail::simulate_exact(ss, r, fs);
  }
  const Eigen::VectorXd x0 = detail::steady_state(ss, r.empty() ? 0.0 : r[0]);
  return detail::simulate_odeint(ss.a, ss.b, ss.c, ss.d, x0, r, fs, stepper);
}

SimulationResult simulate(const Design& design, const Profile& profile, const SimulationOptions& opt) {
  const Part& part = design.part;
  const Effects& fx = opt.effects;
  const bool use_adc = design.simulation.adc.has_value() && fx.adc;
  double fs = opt.sample_rate_hz;
  if (fs == 0.0) fs = use_adc ? design.simulation.adc->sample_rate_hz : 1000.0;
  if (!(fs > 0.0) || !(fs <= 1e9)) throw InputError("--fs: must be in (0, 1e9] Hz, got " + format_shortest(fs));
  const double span = profile.duration_s * fs;
  if (span > 2e8) throw InputError("--fs: " + format_shortest(fs) + " Hz over " + format_shortest(profile.duration_s) +
                                   " s is more than 2e8 samples");
  const std::size_t count = static_cast<std::size_t>(std::floor(span + 1e-9)) + 1;
  const double h = 1.0 / fs;

  std::size_t adc_every = 0;
  if (use_adc) {
    const double ratio = fs / design.simulation.adc->sample_rate_hz;
    const double m = std::round(ratio);
    if (m < 1.0 || std::abs(ratio - m) > 1e-9 * ratio)
      throw InputError("--fs: the sample rate (" + format_shortest(fs) + " Hz) must be a whole multiple of the ADC rate (" +
                       format_shortest(design.simulation.adc->sample_rate_hz) + " Hz)");
    adc_every = static_cast<std::size_t>(m);
  }

  SimulationResult res;
  res.method = opt.method;
  res.seed = opt.seed;
  res.samples = count;
  res.duration_s = static_cast<double>(count - 1) / fs;
  Trace& tr = res.trace;
  tr.sample_rate_hz = fs;
  tr.rate_true_dps.resize(count);
  tr.rate_ref_dps.resize(count);
  std::vector<double> input(count);

  // Rate-referred input of the state space, Eqs. 4.5 to 4.10; each random term its own stream.
  const double fs_range = part.range_dps;
  const double white_sigma = fx.white_noise ? part.noise_density_dps_per_rthz * std::sqrt(fs / 2.0) : 0.0;  // Eq. 4.5
  const double nl = fx.nonlinearity ? 1.5 * part.nonlinearity_percent_fs / 100.0 / fs_range : 0.0;     // Eq. 4.6
  const bool temp = fx.temperature && (part.null_tempco_v_per_k != 0.0 || part.sensitivity_tempco_percent_per_k != 0.0);
  const double jitter = fx.table_jitter ? design.simulation.table.rate_jitter_dps : 0.0;
  const double quantum = fx.photogate ? design.simulation.table.photogate_resolution_dps : 0.0;
  const double bias_sigma = fx.bias_instability ? part.bias_instability_dps / gauss_markov_adev_peak : 0.0;
  const double rrw_step = fx.rate_random_walk ? part.rate_random_walk_dps_per_rt_s * std::sqrt(h) : 0.0;
  Normal white(opt.seed, 1), walk(opt.seed, 3);
  GaussMarkov bias(bias_sigma, part.bias_correlation_s, h, Normal(opt.seed, 2));
  GaussMarkov table(jitter, design.simulation.table.jitter_correlation_s, h, Normal(opt.seed, 4));
  double rrw = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    const double t = static_cast<double>(k) / fs;
    const double cmd = profile.rate(t);
    const double true_rate = jitter > 0.0 ? cmd + table.next() : cmd;
    tr.rate_true_dps[k] = true_rate;
    tr.rate_ref_dps[k] = quantum > 0.0 ? quantum * std::round(cmd / quantum) : cmd;
    double w = true_rate;
    if (temp) {
      const double dt_k = profile.temperature_c(t) - 25.0;  // Eq. 4.7
      w = w * (1.0 + part.sensitivity_tempco_percent_per_k / 100.0 * dt_k) +
          part.null_tempco_v_per_k * dt_k / part.sensitivity_v_per_dps;
    }
    if (nl != 0.0) w += nl * true_rate * true_rate;
    if (bias_sigma > 0.0) w += bias.next();
    if (rrw_step > 0.0) {
      w += rrw;
      rrw += rrw_step * walk();
    }
    if (white_sigma > 0.0) w += white_sigma * white();
    input[k] = w;
  }

  const StateSpace ss = chain_state_space(design);
  const Eigen::MatrixXd y = simulate_state_space(ss, input, fs, opt.method, &res.stepper);

  // Clipping at RATEOUT (output 1), Eq. 4.11; the ADC, Eq. 4.12.
  const bool output_is_rateout = design.output == "rateout";
  tr.output_v.resize(count);
  tr.clipped.assign(count, 0);
  bool clipped_upstream = false;
  for (std::size_t k = 0; k < count; ++k) {
    double v = y(0, static_cast<Eigen::Index>(k));
    if (fx.clipping) {
      const double ro = y(1, static_cast<Eigen::Index>(k));
      if (ro < part.output_min_v || ro > part.output_max_v) {
        tr.clipped[k] = 1;
        if (output_is_rateout)
          v = std::clamp(v, part.output_min_v, part.output_max_v);
        else
          clipped_upstream = true;
      }
    }
    tr.output_v[k] = v;
  }
  if (clipped_upstream)
    res.warnings.push_back("RATEOUT reached its limits; the stages after it see the unclipped signal (flagged as clipped)");
  std::vector<double> adc_v;
  if (use_adc) {
    const AdcSpec& a = *design.simulation.adc;
    const double levels = std::ldexp(1.0, a.bits);
    const double lsb = (a.max_v - a.min_v) / levels;
    tr.adc_code.resize(count);
    adc_v.resize(count);
    std::int64_t code = 0;
    bool sat = false;
    for (std::size_t k = 0; k < count; ++k) {
      if (k % adc_every == 0) {
        const double c = std::floor((tr.output_v[k] - a.min_v) / lsb + 0.5);
        sat = c < 0.0 || c > levels - 1.0;
        code = static_cast<std::int64_t>(std::clamp(c, 0.0, levels - 1.0));
      }
      if (sat) tr.clipped[k] = 1;
      tr.adc_code[k] = code;
      adc_v[k] = a.min_v + static_cast<double>(code) * lsb;
    }
  }
  res.clipped_samples = static_cast<std::size_t>(std::count(tr.clipped.begin(), tr.clipped.end(), 1));

  // Readings: averages over each plateau's windows.
  for (const ReadingWindow& w : profile.reading_windows()) {
    const auto first = static_cast<std::size_t>(std::max(0.0, std::ceil(w.start_s * fs - 1e-9)));
    const auto last = std::min(count, static_cast<std::size_t>(std::max(0.0, std::ceil((w.start_s + w.window_s) * fs - 1e-9))));
    Reading rd;
    rd.group = w.group;
    rd.time_s = w.start_s + 0.5 * w.window_s;
    double sv = 0.0, sr = 0.0;
    std::size_t nv = 0, nr = 0;
    for (std::size_t k = first; k < last; ++k) {
      sr += tr.rate_ref_dps[k];
      ++nr;
      if (tr.clipped[k]) rd.clipped = true;
      if (use_adc) {
        if (k % adc_every != 0) continue;
        sv += adc_v[k];
      } else {
        sv += tr.output_v[k];
      }
      ++nv;
    }
    if (nv == 0)
      throw InputError(profile.name + ": group " + std::to_string(w.group) + ": the averaging window (" +
                       format_shortest(w.window_s) + " s) holds no " + (use_adc ? "ADC conversion" : "sample") +
                       " at " + format_shortest(use_adc ? design.simulation.adc->sample_rate_hz : fs) + " Hz");
    rd.output_v = sv / static_cast<double>(nv);
    rd.rate_ref_dps = sr / static_cast<double>(nr);
    res.readings.push_back(rd);
  }
  for (std::size_t i = 0; i < profile.plateaus.size() && !res.readings.empty(); ++i) {
    ReadingGroup g;
    g.group = static_cast<int>(i) + 1;
    g.rate_dps = profile.plateaus[i].rate_dps;
    double s = 0.0;
    for (const Reading& rd : res.readings)
      if (rd.group == g.group) {
        s += rd.output_v;
        ++g.count;
      }
    g.mean_output_v = g.count ? s / static_cast<double>(g.count) : 0.0;
    res.groups.push_back(g);
  }
  return res;
}

std::string trace_csv(const Trace& tr) {
  const std::size_t count = tr.size();
  const bool adc = !tr.adc_code.empty();
  std::string out;
  // One reservation near the final size (touching fresh pages dominates the cost), then appends.
  out.reserve(64 + count * (adc ? 80 : 72));
  out += adc ? "time_s,rate_true_dps,rate_ref_dps,output_v,adc_code\n" : "time_s,rate_true_dps,rate_ref_dps,output_v\n";
  for (std::size_t k = 0; k < count; ++k) {
    append_number(out, static_cast<double>(k) / tr.sample_rate_hz);
    out += ',';
    append_number(out, tr.rate_true_dps[k]);
    out += ',';
    append_number(out, tr.rate_ref_dps[k]);
    out += ',';
    append_number(out, tr.output_v[k]);
    if (adc) {
      out += ',';
      append_integer(out, tr.adc_code[k]);
    }
    out += '\n';
  }
  return out;
}

std::string readings_csv(const std::vector<Reading>& readings) {
  std::string out = "group,rate_ref_dps,output_v,time_s,clipped\n";
  for (const Reading& r : readings) {
    append_integer(out, r.group);
    out += ',';
    append_number(out, r.rate_ref_dps);
    out += ',';
    append_number(out, r.output_v);
    out += ',';
    append_number(out, r.time_s);
    out += r.clipped ? ",1\n" : ",0\n";
  }
  return out;
}

}  // namespace gyrochain
