// The bill of materials of a design: every external part and stage element with its value,
// tolerance and preferred-value series.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "gyrochain/design.hpp"

namespace gyrochain {

/// What a line of the bill of materials is.
enum class BomKind { gyro, resistor, capacitor, opamp, voltage_source, current_source, controlled_source, connection, note };

/// "gyro", "resistor", "capacitor", "op-amp", "voltage source", "current source", "controlled
/// source", "connection" (a pin to tie or drive) or "note" (the JSON's and text's "kind").
const char* to_string(BomKind kind);

/// A capacitor's dielectric (capacitor_dielectric).
enum class Dielectric { c0g_np0, film_pps, x7r };

/// "C0G/NP0", "film (PPS)" or "X7R" (the BOM's text, JSON, CSV and the report).
const char* to_string(Dielectric dielectric);

/// One line of the bill of materials.
struct BomLine {
  std::string ref;         ///< "U1" (the gyro), "COUT", "REXT", or the stage element's name
  BomKind kind = BomKind::gyro;
  double value = 0.0;      ///< SI value (ohm, F, V); 0 for the gyro and op-amps
  double tolerance = 0.0;  ///< relative half-width (0 for a support part whose sheet gives none: tolerance_given)
  std::string value_text;  ///< engineering notation with its unit, "267 kOhm", "22 nF", "ADXRS150"
  std::optional<ESeries> series;  ///< the series it is named in (series_name), none when the value is in no series
  std::string role;        ///< what it does, e.g. "sets the bandwidth with ROUT' (Eq. 1.6)"
  std::string mpn = {};      ///< a catalogue op-amp's part number ("OPA320"), "" when the design names none
  std::string manufacturer = {};  ///< its manufacturer, "" when none
  /// Capacitors: the rating to buy as every listing words it (design, the report, the JSON's
  /// voltage_rating_text, bom-csv's Voltage): "10 V", or for a pin above the supply the rating with
  /// that pin's voltage as its reason, "50 V (at least twice the 20 V its pins reach: ...)"; "" otherwise.
  std::string voltage_text = {};
  std::optional<Dielectric> dielectric = {};  ///< capacitors: capacitor_dielectric(value, reservoir); none for other lines
  double voltage_rating_v = 0.0;  ///< capacitors: the least standard rating >= 2 x the highest voltage; else 0
  double pin_max_v = 0.0;         ///< a support capacitor: the voltage its pins reach (the part file's max_v), 0 = the supply's
  bool support = false;  ///< the part's own support part: value and tolerance from its data sheet, so
                         ///< its series is its tolerance's wherever a series is asked (one series per part)
  bool tolerance_given = true;  ///< false for a support part whose sheet gives no tolerance (the
                                ///< listings say "not given"; no series then)
};

/// A capacitor's dielectric by value: C0G/NP0 up to 100 nF (no DC-bias, ageing or piezo change
/// of the value that sets a pole), film (PPS) above; above 100 nF, the ADC pin's charge
/// reservoir (`reservoir`: CRES, Eq. 9.24-9.25), which sets no pole in the band, X7R.
Dielectric capacitor_dielectric(double farads, bool reservoir = false);

/// The least of the standard ratings 6.3, 10, 16, 25, 50, 100 V at or above twice `highest_v`.
double capacitor_voltage_rating(double highest_v);

/// The bill of materials: the part first, then CMID, COUT, REXT, RNULL, then the stages in order.
std::vector<BomLine> bill_of_materials(const Design& design);

/// A line's series by name, "E96", "E12", ..., or "" when it has none (the BOM's text and JSON).
inline std::string series_name(const BomLine& line) { return line.series ? to_string(*line.series) : std::string(); }

}  // namespace gyrochain
