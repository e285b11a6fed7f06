// Export of a design's netlist as an ngspice deck.
#pragma once

#include <optional>
#include <string>

#include "gyrochain/design.hpp"

namespace gyrochain {

/// Analyses and outputs to put in the deck.
struct SpiceOptions {
  std::optional<double> ac_from_hz, ac_to_hz;  ///< .ac dec PPD FROM TO when set
  int ac_points_per_decade = 100;
  std::optional<double> tran_step_s, tran_stop_s;  ///< .tran STEP STOP when set
  std::optional<double> tran_max_step_s;  ///< .tran STEP STOP 0 TMAX when set (maximum time step, s)
  std::string spice_options;  ///< when set, an ".options ..." line with this text (e.g. "reltol=1e-9")
  double tran_rate_dps = 100.0;  ///< rate step for .tran, ramped 0 -> rate over one STEP
  double ideal_opamp_gain = 1e9;  ///< VCVS gain standing in for an ideal op-amp (V/V)
  std::string wrdata_file;        ///< when set, a .control block runs and writes v(output)
};

/// The ngspice deck of the design's netlist. Element names are those of the netlist; a stage
/// name whose first letter is not its SPICE type letter gets that letter prefixed. V(rate), in
/// volts, stands for the rate in deg/s: AC 1 on it gives H in V/(deg/s).
std::string spice_deck(const Design& design, const SpiceOptions& options);

}  // namespace gyrochain
