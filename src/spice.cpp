// ngspice deck export of the chain netlist.
#include "gyrochain/spice.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <sstream>

#include "gyrochain/chain.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/netlist.hpp"
#include "gyrochain/transfer.hpp"
#include "gyrochain/units.hpp"

namespace gyrochain {

namespace {

// The deck is referenced to VREF: SPICE node 0 is the chain's vref node and the chain's ground
// is the node `gnd_0v` (ngspice takes "gnd" for node 0, so it gets another name). The ideal
// op-amps' VCVS then drive their outputs from VREF, where the chain's signals sit, and the
// 1/gain error of the VCVS scales with the swing from VREF rather than from ground
// (docs/simulation.md, "ngspice").

SpiceNodeMap node_map(const Netlist& net) {
  SpiceNodeMap m;
  if (!net.has_node("vref")) return m;
  m.vref_is_0 = true;
  m.ground = "gnd_0v";
  for (;;) {
    bool clash = false;
    for (const std::string& n : net.nodes()) {
      std::string l = n;
      for (char& c : l) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      clash = clash || l == m.ground;
    }
    if (!clash) return m;
    m.ground += "_";
  }
}

std::string spice_name(char letter, const std::string& name) {
  if (!name.empty() && std::toupper(static_cast<unsigned char>(name[0])) == letter) return name;
  return std::string(1, letter) + name;
}

std::string num(double v) { return format_shortest(v); }

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The .options every --tran deck carries, before the user's own (docs/user-guide.md, `spice`).
// ngspice's output interpolated onto the STEP grid, and the second-order Gear rule: the
// trapezoidal rule rings on a finite-GBW op-amp's MHz pole and crawls (0.4 s of
// designs/adxrs150_adc.json: over 300 s at TMAX 1e-5 s, 0.42 s with Gear; docs/user-guide.md).
constexpr const char* tran_default_options = "interp method=gear";

// The output's voltage from the chain's ground, as ngspice names the vector.
std::string output_vector(const SpiceNodeMap& node, const std::string& output) {
  if (node(output) == "0") return "v(" + node.ground + ")*-1";  // output at VREF: 0 - v(ground)
  return node.ground == "0" ? "v(" + node(output) + ")" : "v(" + node(output) + "," + node.ground + ")";
}

}  // namespace

std::string spice_element_lines(const Netlist& net, const SpiceNodeMap& node, double ideal_opamp_gain) {
  std::ostringstream s;
  const std::string gnd = node("gnd");
  for (const Element& e : net.elements()) {
    const auto& n = e.nodes;
    switch (e.kind) {
      case ElementKind::resistor:
        s << spice_name('R', e.name) << " " << node(n[0]) << " " << node(n[1]) << " " << num(e.value) << "\n";
        break;
      case ElementKind::capacitor:
        s << spice_name('C', e.name) << " " << node(n[0]) << " " << node(n[1]) << " " << num(e.value) << "\n";
        break;
      case ElementKind::vsource:
      case ElementKind::isource: {
        const char letter = e.kind == ElementKind::vsource ? 'V' : 'I';
        if (e.rate_gain != 0.0) {
          // value + rate_gain * V(rate): a DC source in series with a controlled source.
          const std::string mid = lower("n_" + e.name);
          if (letter == 'V') {
            s << "E" << e.name << " " << node(n[0]) << " " << mid << " rate " << node.rate_ref << " " << num(e.rate_gain) << "\n";
            s << spice_name('V', e.name) << " " << mid << " " << node(n[1]) << " DC " << num(e.value) << "\n";
          } else {
            s << "G" << e.name << " " << node(n[0]) << " " << node(n[1]) << " rate " << node.rate_ref << " " << num(e.rate_gain) << "\n";
            s << spice_name('I', e.name) << " " << node(n[0]) << " " << node(n[1]) << " DC " << num(e.value) << "\n";
          }
        } else {
          s << spice_name(letter, e.name) << " " << node(n[0]) << " " << node(n[1]) << " DC " << num(e.value) << "\n";
        }
        break;
      }
      case ElementKind::vcvs:
        s << spice_name('E', e.name) << " " << node(n[0]) << " " << node(n[1]) << " " << node(n[2]) << " "
          << node(n[3]) << " " << num(e.gain) << "\n";
        break;
      case ElementKind::opamp: {
        const std::string ip = node(n[0]), in = node(n[1]), out = node(n[2]);
        if (e.gain <= 0.0) {
          s << spice_name('E', e.name) << " " << out << " " << node.opamp_ref << " " << ip << " " << in << " "
            << num(ideal_opamp_gain) << "\n";
        } else if (e.gbw_hz <= 0.0) {
          // A finite-gain op-amp's output is v(out) = A0 (v+ - v-) from ground, as in the netlist (Eq. 2.2).
          s << spice_name('E', e.name) << " " << out << " " << gnd << " " << ip << " " << in << " " << num(e.gain)
            << "\n";
        } else {
          // A(s) = A0/(1 + s A0/(2 pi GBW)): gain stage, 1-ohm RC pole, unity buffer, all from ground.
          const std::string x = lower(e.name) + "_x", y = lower(e.name) + "_y";
          s << spice_name('E', e.name) << " " << x << " " << gnd << " " << ip << " " << in << " " << num(e.gain)
            << "\n";
          s << "R" << e.name << "_p " << x << " " << y << " 1\n";
          s << "C" << e.name << "_p " << y << " " << gnd << " " << num(e.gain / (2.0 * std::numbers::pi * e.gbw_hz))
            << "\n";
          s << "E" << e.name << "_o " << out << " " << gnd << " " << y << " " << gnd << " 1\n";
        }
        break;
      }
    }
  }
  return s.str();
}


std::string spice_deck(const Chain& chain, const SpiceOptions& o) {
  const Design& design = chain.design();
  const Netlist& net = chain.netlist();
  const SpiceNodeMap node = node_map(net);
  const std::string gnd = node("gnd");
  std::ostringstream s;
  s << "* gyrochain: " << design.part.model << " chain, design " << design.name;
  if (!design.file.empty()) s << " (" << design.file << ")";
  s << "\n* V(rate) in volts stands for the input rate in deg/s; output node " << design.output
    << "\n* ideal op-amps are VCVS of gain " << num(o.ideal_opamp_gain) << ", their outputs driven from node 0\n";
  if (node.vref_is_0)
    s << "* node 0 is VREF; the chain's ground is node " << gnd << ": read a node's voltage as v(node, " << gnd
      << ")\n";
  if (!chain.external_mid_capacitor())  // theory Eq. 1.12
    s << "* no CMID pin: RSEN1, CMID, RSEN2 model the internal demodulator low-pass at "
      << num(design.part.bandwidth_limit_hz) << " Hz (docs/theory.md Eq. 1.12)\n";
  s << "VRATE rate 0 DC 0 AC 1";
  if (!o.tran_pwl.empty()) {
    s << " PWL(";
    for (std::size_t i = 0; i < o.tran_pwl.size(); ++i)
      s << (i == 0 ? "" : i % 4 == 0 ? "\n+ " : " ") << num(o.tran_pwl[i].first) << " " << num(o.tran_pwl[i].second);
    s << ")";
  } else if (o.tran_step_s) {
    s << " PWL(0 0 " << num(*o.tran_step_s) << " " << num(o.tran_rate_dps) << ")";
  }
  s << "\n";
  s << spice_element_lines(net, node, o.ideal_opamp_gain);
  if (o.ac_from_hz && o.ac_to_hz)
    s << ".ac dec " << o.ac_points_per_decade << " " << num(*o.ac_from_hz) << " " << num(*o.ac_to_hz) << "\n";
  if (o.tran_step_s && o.tran_stop_s) {
    // Robust defaults (docs/user-guide.md, `spice`); a user's --max-step and --options win.
    const double tmax = o.tran_max_step_s ? *o.tran_max_step_s
                                          : spice_default_max_step_s(chain, *o.tran_step_s, *o.tran_stop_s);
    if (!o.tran_max_step_s)
      s << "* TMAX: min(STEP/10, 2e-3/|p|) for the fastest pole p below pi/STEP, at least STOP/2e6"
           " (docs/user-guide.md)\n";
    s << ".tran " << num(*o.tran_step_s) << " " << num(*o.tran_stop_s) << " 0 " << num(tmax) << "\n";
    s << ".options " << tran_default_options << "\n";
  }
  if (!o.spice_options.empty()) s << ".options " << o.spice_options << "\n";
  if (!o.wrdata_file.empty()) {
    s << ".control\nset wr_singlescale\nset wr_vecnames\noption numdgt=15\nrun\nwrdata "
      << o.wrdata_file << " " << output_vector(node, design.output) << "\nquit\n.endc\n";
  }
  s << ".end\n";
  return s.str();
}


double spice_default_max_step_s(const Chain& chain, double step_s, double stop_s) {
  if (!(step_s > 0.0) || !(stop_s >= step_s) || !std::isfinite(stop_s))
    throw InputError("step_s", "need 0 < step_s <= stop_s, got " + num(step_s) + " s and " + num(stop_s) + " s");
  double fastest_rad_s = 0.0;  // the fastest pole the STEP grid resolves
  for (const double f_hz : chain.transfer().pole_magnitudes_hz()) {
    const double w = 2.0 * std::numbers::pi * f_hz;
    if (w < std::numbers::pi / step_s) fastest_rad_s = std::max(fastest_rad_s, w);
  }
  double tmax = step_s / 10.0;
  if (fastest_rad_s > 0.0) tmax = std::min(tmax, 2e-3 / fastest_rad_s);
  tmax = std::max(tmax, stop_s / 2e6);
  // Two significant digits, rounded down; dividing by an exact power of ten keeps the deck's
  // number short (5e-6, not 5.000000000000001e-6).
  const double digits = 1.0 - std::floor(std::log10(tmax));
  if (digits < 0.0) return tmax;
  const double scale = std::pow(10.0, digits);
  return std::floor(tmax * scale + 1e-9) / scale;
}

namespace {

// The PWL points of rate(t) sampled at k * step_s (see spice_rate_pwl).
template <class Rate>
std::vector<std::pair<double, double>> sampled_pwl(const Rate& rate, double step_s, double stop_s) {
  if (!(step_s > 0.0) || !(stop_s >= step_s) || !std::isfinite(stop_s))
    throw InputError("step_s", "need 0 < step_s <= stop_s, got " + num(step_s) + " s and " + num(stop_s) + " s");
  const double span = stop_s / step_s;
  if (span > 1e7) throw InputError("stop_s", num(stop_s) + " s at " + num(step_s) + " s is more than 1e7 samples");
  const auto last = static_cast<std::size_t>(std::floor(span + 1e-9));
  // t_k = k / fs exactly as the simulation computes it, so both paths see the same samples.
  const double fs = 1.0 / step_s;
  auto at = [&](std::size_t k) {
    const double t = static_cast<double>(k) / fs;
    return std::pair<double, double>{t, rate(t)};
  };
  // Keep a sample unless the line from the last kept sample through its successor passes
  // within 1e-12 deg/s (relative to rates above 1 deg/s) of it: the PWL then differs from the
  // sampled input by no more than that anywhere.
  std::vector<std::pair<double, double>> pts{at(0)};
  std::size_t kept = 0;
  double slope = 0.0;  // deg/s per sample from the last kept sample
  if (last >= 1) slope = at(1).second - pts[0].second;
  for (std::size_t k = 2; k <= last; ++k) {
    const auto next = at(k);
    const double base = pts.back().second;
    const double line = base + static_cast<double>(k - kept) * slope;
    const double tol = 1e-12 * std::max({1.0, std::abs(base), std::abs(next.second)});
    if (std::abs(next.second - line) > tol) {
      pts.push_back(at(k - 1));
      kept = k - 1;
      slope = next.second - pts.back().second;
    }
  }
  if (last >= 1) pts.push_back(at(last));
  return pts;
}

}  // namespace

std::vector<std::pair<double, double>> spice_rate_pwl(const Profile& profile, double step_s, double stop_s) {
  return sampled_pwl([&profile](double t) { return profile.rate(t); }, step_s, stop_s);
}

std::vector<std::pair<double, double>> spice_rate_pwl(const Profile& profile, double step_s, double stop_s,
                                                      const Part& part, SpreadColumn column) {
  const std::optional<SelfTestRates> st = self_test_rates(part, profile, column);  // Eq. 1.14
  if (!st) return spice_rate_pwl(profile, step_s, stop_s);
  return sampled_pwl([&](double t) { return profile.rate(t) + st->rate_dps(profile.self_test(t)); },
      step_s, stop_s);
}

}  // namespace gyrochain
