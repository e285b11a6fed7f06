// The bill of materials of a design: the part, CMID, COUT, REXT, RNULL and the stage elements,
// each with its value, tolerance and the preferred-value series of that tolerance.
#include "gyrochain/bom.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include <fmt/core.h>

#include "gyrochain/chain.hpp"
#include "gyrochain/error.hpp"
#include "gyrochain/eseries.hpp"
#include "gyrochain/opamp.hpp"
#include "gyrochain/units.hpp"

namespace gyrochain {

namespace {

// The series a part of this tolerance is sold in (IEC 60063: E6 +/-20 %, E12 +/-10 %, E24 +/-5 %,
// E48 +/-2 %, E96 +/-1 %, E192 +/-0.5 % and tighter), when the value is in it; otherwise the
// nearest coarser series that holds the value (an E24 value bought at 1 %), or none when none does.
// The smallest series holding the value is not the answer: a 1 % 10 kOhm resistor is in E6, and
// "E6" reads as a 20 % part to purchasing (issue 27).
std::optional<ESeries> series_of(double value, double tolerance) {
  if (!(value > 0.0)) return std::nullopt;
  constexpr std::array<std::pair<ESeries, double>, 6> by_tolerance = {{{ESeries::e192, 0.005}, {ESeries::e96, 0.01},
                                                                      {ESeries::e48, 0.02}, {ESeries::e24, 0.05},
                                                                      {ESeries::e12, 0.10}, {ESeries::e6, 0.20}}};
  std::size_t first = by_tolerance.size() - 1;
  for (std::size_t i = 0; i < by_tolerance.size(); ++i)
    if (tolerance <= by_tolerance[i].second * (1.0 + 1e-9)) {
      first = i;
      break;
    }
  for (std::size_t i = first; i < by_tolerance.size(); ++i) {
    const ESeriesBracket b = eseries_bracket(value, by_tolerance[i].first);
    if (b.below == b.above) return by_tolerance[i].first;
  }
  return std::nullopt;
}

BomLine passive(std::string ref, BomKind kind, Unit unit, double value, double tolerance, std::string role) {
  return {std::move(ref), kind, value, tolerance, format_engineering(value, unit), series_of(value, tolerance), std::move(role)};
}

// The charge reservoir `design` puts at the ADC pin (designs/README.md): CRES from adc to gnd.
bool is_reservoir(const StageElement& e) {
  return e.kind == StageKind::capacitor && e.name == "CRES" && e.nodes == std::vector<std::string>{"adc", "gnd"};
}

BomLine stage_line(const StageElement& e) {
  const std::string between = e.nodes.size() >= 2 ? "between nodes " + e.nodes[0] + " and " + e.nodes[1] : "";
  switch (e.kind) {
    case StageKind::resistor: return passive(e.name, BomKind::resistor, Unit::ohm, e.value, e.tolerance, "stage resistor " + between);
    case StageKind::capacitor:
      if (is_reservoir(e))
        return passive(e.name, BomKind::capacitor, Unit::farad, e.value, e.tolerance,
                       "the ADC pin's charge reservoir " + between +
                           " (Eq. 9.24-9.25): its charge, not a pole in the band, is what it is for" +
                           (e.value > 100e-9 * (1.0 + 1e-9)
                                ? "; an X7R part's value falls with DC bias: this is the value needed at the pin's voltage"
                                : ""));
      return passive(e.name, BomKind::capacitor, Unit::farad, e.value, e.tolerance, "stage capacitor " + between);
    case StageKind::vsource:
      return {e.name, BomKind::voltage_source, e.value, e.tolerance, format_engineering(e.value, Unit::volt), std::nullopt,
              "reference voltage, node " + e.nodes[0] + " above " + e.nodes[1]};
    case StageKind::isource:
      return {e.name, BomKind::current_source, e.value, e.tolerance, format_engineering(e.value, Unit::ampere), std::nullopt,
              "current source from node " + e.nodes[0] + " to " + e.nodes[1]};
    case StageKind::vcvs:
      return {e.name, BomKind::controlled_source, 0.0, 0.0, fmt::format("gain {:.4g} V/V", e.gain), std::nullopt,
              "ideal gain block, output " + between};
    case StageKind::opamp: {
      std::string text = e.gain > 0.0 ? "A0 " + format_shortest(e.gain) : std::string("ideal");
      if (e.gbw_hz > 0.0) text += ", GBW " + format_engineering(e.gbw_hz, Unit::hertz);
      BomLine b{e.name, BomKind::opamp, 0.0, 0.0, text, std::nullopt,
                "op-amp stage: in+ " + e.nodes[0] + ", in- " + e.nodes[1] + ", out " + e.nodes[2]};
      if (!e.model.empty()) {  // a catalogue part (Eq. 10.1): the BOM names it
        b.mpn = e.model;
        b.value_text = e.gain > 0.0 ? fmt::format("{} (A0 {:.4g} dB", e.model, 20.0 * std::log10(e.gain)) : e.model + " (ideal";
        if (e.gbw_hz > 0.0) b.value_text += ", GBW " + format_engineering(e.gbw_hz, Unit::hertz);
        b.value_text += ")";
        try {
          b.manufacturer = find_opamp(e.model, default_opamp_dirs()).manufacturer;
        } catch (const InputError&) {
          b.manufacturer = "";  // the catalogue moved since the design was read: the MPN still stands
        }
      }
      return b;
    }
  }
  return {};
}

}  // namespace

const char* to_string(BomKind kind) {
  switch (kind) {
    case BomKind::gyro: return "gyro";
    case BomKind::resistor: return "resistor";
    case BomKind::capacitor: return "capacitor";
    case BomKind::opamp: return "op-amp";
    case BomKind::voltage_source: return "voltage source";
    case BomKind::current_source: return "current source";
    case BomKind::controlled_source: return "controlled source";
    case BomKind::connection: return "connection";
    case BomKind::note: return "note";
  }
  return "gyro";
}

const char* to_string(Dielectric dielectric) {
  if (dielectric == Dielectric::x7r) return "X7R";
  return dielectric == Dielectric::c0g_np0 ? "C0G/NP0" : "film (PPS)";
}

// Eq. 9.22. The reservoir's charge is what matters, not a pole: a film part of a microfarad is no
// chip of the BOM's package, an X7R one is.
Dielectric capacitor_dielectric(double farads, bool reservoir) {
  if (farads <= 100e-9 * (1.0 + 1e-9)) return Dielectric::c0g_np0;
  return reservoir ? Dielectric::x7r : Dielectric::film_pps;
}

double capacitor_voltage_rating(double highest_v) {
  for (double r : {6.3, 10.0, 16.0, 25.0, 50.0, 100.0})
    if (r >= 2.0 * highest_v) return r;
  return 2.0 * highest_v;
}

std::vector<BomLine> bill_of_materials(const Design& d) {
  std::vector<BomLine> out;
  out.push_back({"U1", BomKind::gyro, 0.0, 0.0, d.part.model, std::nullopt,
                 fmt::format("rate gyro, S0 {:.4g} mV/(deg/s), rated +/-{:.4g} deg/s",
                             d.part.sensitivity_v_per_dps * 1e3, d.part.range_dps)});
  // The part's own support parts from its datasheet application circuit (designs/README.md,
  // "Support parts"): charge pump, decoupling, and what to do with the self-test pins.
  std::map<std::size_t, std::string> pin_reason;  // line -> why its pins reach pin_max_v
  for (const SupportPart& s : d.part.support) {
    std::string pins;
    for (const std::string& pin : s.pins) pins += (pins.empty() ? "" : ", ") + pin;
    const std::string role = s.role + " [" + pins + "; " + s.source + "]";
    if (s.kind == SupportKind::capacitor) {
      // Its tolerance where its sheet prints one (the ADXRS646-EP's +/-5 %), and then the series of
      // that tolerance; where none does, none is made up: every listing says "not given", and it
      // has no series (a series would claim a tolerance).
      out.push_back(passive(s.ref, BomKind::capacitor, Unit::farad, s.value, s.tolerance.value_or(0.0), role));
      out.back().support = true;  // not chosen from a requirements' series
      out.back().tolerance_given = s.tolerance.has_value();
      if (!s.tolerance) out.back().series.reset();
      if (s.max_v) {
        out.back().pin_max_v = *s.max_v;
        pin_reason[out.size() - 1] = s.max_v_source;
      }
    } else
      out.push_back({s.ref, BomKind::connection, 0.0, 0.0, "no part", std::nullopt, role});
  }
  if (!d.part.support_unconfirmed.empty())
    out.push_back({"U1-support", BomKind::note, 0.0, 0.0, "unconfirmed", std::nullopt,
                   d.part.model + "'s support parts: " + d.part.support_unconfirmed});
  // The support components on the part's pins, from the chain's table: a part without the CMID
  // pin has its internal pole there, a row of the part, not a component to buy (Eq. 1.12).
  for (const ChainElement& r : chain_elements(d)) {
    if (r.role != ElementRole::external) continue;
    const Element& e = r.element;
    if (e.name == "CMID")
      out.push_back(passive("CMID", BomKind::capacitor, Unit::farad, e.value, r.tolerance,
                            "with RSEN1 || RSEN2 sets the demodulator pole f_mid (Eq. 1.5)"));
    else if (e.name == "COUT")
      out.push_back(passive("COUT", BomKind::capacitor, Unit::farad, e.value, r.tolerance,
                            "with ROUT' sets the output pole f_out (Eq. 1.6)"));
    else if (e.name == "REXT")
      out.push_back(passive("REXT", BomKind::resistor, Unit::ohm, e.value, r.tolerance,
                            "RATEOUT to SUMJ, parallel to ROUT: widens the range (Eq. 1.2)"));
    else if (e.name == "RNULL")
      out.push_back(passive("RNULL", BomKind::resistor, Unit::ohm, e.value, r.tolerance,
                            std::string("SUMJ to ") + (d.rnull_to == NullRail::gnd ? "GND: raises" : "VS: lowers") +
                                " the null (Eq. 1.4)"));
  }
  for (const StageElement& e : d.stages) {
    out.push_back(stage_line(e));
    if (is_reservoir(e)) out.back().dielectric = capacitor_dielectric(e.value, true);
  }
  // Item 7: every node of the single-supply chain lies between 0 V and the supply (or VRATIO).
  const double highest_v = d.vratio_v ? std::max(*d.vratio_v, d.part.supply_v) : d.part.supply_v;
  for (std::size_t i = 0; i < out.size(); ++i)
    if (BomLine& b = out[i]; b.kind == BomKind::capacitor) {
      if (!b.dielectric) b.dielectric = capacitor_dielectric(b.value);
      // A support part's pin may sit above the supply (the charge pump's 18-20 V): its rating, in
      // every listing, says so.
      b.voltage_rating_v = capacitor_voltage_rating(std::max(highest_v, b.pin_max_v));
      b.voltage_text = b.pin_max_v > highest_v
                           ? fmt::format("{:g} V (at least twice the {:g} V its pins reach: {})", b.voltage_rating_v,
                                         b.pin_max_v, pin_reason.at(i))
                           : fmt::format("{:g} V", b.voltage_rating_v);
    }
  // A design made by `design` names the series its requirements asked for, where the value is in
  // it (issue 27); the gyro's own support parts keep their sheet's tolerance's series, or none (issue 26).
  if (d.series)
    for (BomLine& b : out) {
      const bool resistor = b.kind == BomKind::resistor, capacitor = b.kind == BomKind::capacitor;
      if ((!resistor && !capacitor) || b.support) continue;
      const ESeries asked = resistor ? d.series->resistor : d.series->capacitor;
      const ESeriesBracket br = eseries_bracket(b.value, asked);
      if (br.below == br.above) b.series = asked;
    }
  return out;
}

}  // namespace gyrochain
