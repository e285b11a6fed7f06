// The chain's range: the rate span over which no node leaves its limits (docs/theory.md Eq. 8.1-8.3).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "gyrochain/design.hpp"

namespace gyrochain {

/// Who sets a node's limit.
enum class LimitKind {
  none,                     ///< no limit (a NodeRange side no limit sets)
  rateout_swing,            ///< the part's RATEOUT swing (part.output_min_v/output_max_v)
  opamp_swing,              ///< an op-amp stage's output swing (swing_min_v/swing_max_v)
  opamp_input_common_mode,  ///< an op-amp stage's input common-mode range at in+ (cm_min_v/cm_max_v, Eq. 10.1)
  adc_input_span,           ///< the ADC's input span (simulation.adc.min_v/max_v)
};

/// One voltage limit on one node of the chain.
struct NodeLimit {
  std::string node;     ///< netlist node the limit applies to (e.g. "rateout", "adc")
  LimitKind kind = LimitKind::none;  ///< who sets it (limit_name)
  std::string stage;    ///< the op-amp stage of an opamp_swing or opamp_input_common_mode limit, "" else
  std::string key;      ///< the design-file key of the limit, e.g. "part.output_max_v"
  double limit_v = 0.0; ///< the limit (V)
  bool upper = false;   ///< true for a highest voltage, false for a lowest
};

/// Who sets a limit, in words (info's text and --json's "limit", the range warnings and the
/// requirements' rows): "RATEOUT swing", "UBUF swing" (the stage's name), "UBUF input common
/// mode", "ADC input span", or "" for none.
std::string limit_name(const NodeLimit& limit);

/// DC transfer of one limited node and the rates at which it meets its limits.
struct NodeRange {
  std::string node;
  double null_v = 0.0;                 ///< node voltage at zero rate (V), Eq. 2.6
  double gain_v_per_dps = 0.0;         ///< DC gain from rate to the node (V/(deg/s)), Eq. 2.6
  std::vector<NodeLimit> limits;       ///< the limits on this node
  double min_dps = 0.0;                ///< lowest rate that keeps the node within its limits (deg/s), Eq. 8.1
  double max_dps = 0.0;                ///< highest such rate (deg/s), Eq. 8.1
  NodeLimit limit_min, limit_max;      ///< the limits that set min_dps and max_dps
};

/// The chain's range (Eq. 8.2): the intersection of every limited node's range.
struct ChainRange {
  double min_dps = 0.0;             ///< the tightest lower rate over all nodes (deg/s)
  double max_dps = 0.0;             ///< the tightest upper rate over all nodes (deg/s)
  NodeLimit limit_min, limit_max;   ///< the node and limit that set each side
  std::string output_node;          ///< the design's output node
  std::vector<NodeRange> nodes;     ///< every limited node: RATEOUT, op-amps with a swing, the ADC node
  std::vector<std::string> warnings;  ///< a node whose null is outside its limits (an empty range)
};

/// The limits a design puts on its nodes: RATEOUT's swing (part output_min_v/output_max_v), each
/// op-amp stage's swing_min_v/swing_max_v where given, and the ADC's min_v/max_v at the output
/// node when the design has an ADC.
std::vector<NodeLimit> node_limits(const Design& design);

/// The rate span over which a node of null null_v (V) and DC gain gain_v_per_dps (V/(deg/s))
/// stays within [lo_v, hi_v] (Eq. 8.1); the ends swap for a negative gain; a zero gain gives
/// -inf..+inf when the null is inside, else an empty span (min > max).
struct RateSpan {
  double min_dps = 0.0;
  double max_dps = 0.0;
};
RateSpan node_rate_span(double null_v, double gain_v_per_dps, double lo_v, double hi_v) noexcept;

/// The part's rated range beside the chain's swing range (Eq. 1.16): the smaller is "usable".
struct RatedRange {
  double rated_dps = 0.0;              ///< the part's rated range after REXT, +/- (deg/s), Eq. 1.16
  std::optional<double> rated_typ_dps; ///< the sheet's typical range after REXT, where given (deg/s)
  double multiplier = 1.0;             ///< ROUT/ROUT' (the 4x cap not applied)
  bool capped = false;                 ///< rated_dps is the part's rate_limit_dps
  double swing_min_dps = 0.0, swing_max_dps = 0.0;    ///< the chain's range (Eq. 8.2)
  double usable_min_dps = 0.0, usable_max_dps = 0.0;  ///< the intersection of the two
};

/// The rated range of a part at ROUT' = rout_eff_ohm beside a swing range [swing_min, swing_max].
RatedRange rated_range(const Part& part, double rout_eff_ohm, double swing_min_dps, double swing_max_dps);

/// The rated range of the design's part after its REXT, beside the chain's range `swing`.
RatedRange rated_range(const Design& design, const ChainRange& swing);

/// A warning when a requested span [min_dps, max_dps] reaches past the rated range, naming
/// both; "" when it stays within.
std::string rated_range_warning(const RatedRange& r, double min_dps, double max_dps);

/// The nodes node_limits() limits, each once, in order of first limit: the outputs the chain's
/// state space carries after the output node and RATEOUT (Chain::state_space()).
std::vector<std::string> limited_nodes(const Design& design);

class Chain;

/// The chain's range from the chain's DC solves at two rates (Eq. 2.6, 8.1-8.2).
ChainRange chain_range(const Chain& chain);


}  // namespace gyrochain
