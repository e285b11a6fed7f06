// Plausibility checks of a design's component values: a unit slip ("22u" for "22n") is legal
// but orders of magnitude from the usual range, so it gets a warning, not an error.
#include <string>
#include <vector>

#include "gyrochain/design.hpp"
#include "gyrochain/units.hpp"
#include "usual_values.hpp"

namespace gyrochain {

namespace {

// The usual ranges (designs/README.md, "Usual values"): a value outside is worth a second look.
struct Usual {
  double lo, hi;
};
constexpr Usual usual_cmid{1e-9, 10e-6};     // f_mid 35 kHz to 3.5 Hz with RSEN1 || RSEN2 = 4.5 kohm
constexpr Usual usual_cout{100e-12, 2.2e-6}; // f_out 8.8 kHz to 0.4 Hz with ROUT = 180 kohm
constexpr Usual usual_rext{10e3, 100e6};     // below 60 kohm is past the 4x headroom; above, no effect
constexpr Usual usual_rnull{100e3, 1e9};     // null shifts of 4.5 V to 0.5 mV
constexpr Usual usual_stage_r{1.0, 100e6};
constexpr Usual usual_stage_c{1e-12, 100e-6};

void check(std::vector<std::string>& out, const std::string& name, double v, Unit unit, Usual u) {
  if (v >= u.lo && v <= u.hi) return;
  out.push_back(name + " = " + format_engineering(v, unit, 4) + " is outside its usual range (" +
                format_engineering(u.lo, unit, 3) + " to " + format_engineering(u.hi, unit, 3) +
                ", designs/README.md): a unit slip?");
}

}  // namespace

std::vector<std::string> unusual_values(const Design& d) {
  std::vector<std::string> out;
  if (const CoreElement* mid = d.part.external_mid_capacitor())  // else the model's own (Eq. 1.12)
    check(out, mid->name, d.cmid.value, Unit::farad, usual_cmid);
  check(out, "COUT", d.cout.value, Unit::farad, usual_cout);
  if (d.rext) check(out, "REXT", d.rext->value, Unit::ohm, usual_rext);
  if (d.rnull) check(out, "RNULL", d.rnull->value, Unit::ohm, usual_rnull);
  for (const auto& e : d.stages) {
    if (e.kind == StageKind::resistor) check(out, e.name, e.value, Unit::ohm, usual_stage_r);
    if (e.kind == StageKind::capacitor) check(out, e.name, e.value, Unit::farad, usual_stage_c);
  }
  return out;
}

double detail::usual_cmid_min_f() noexcept { return usual_cmid.lo; }
double detail::usual_cout_min_f() noexcept { return usual_cout.lo; }

}  // namespace gyrochain
