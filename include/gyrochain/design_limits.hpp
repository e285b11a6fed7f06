// The part values a design file takes (read_design refuses others). The synthesis keeps inside
// them, so every design it writes loads (issue 26).
#pragma once

namespace gyrochain {

inline constexpr double min_component_ohm = 1e-3;    ///< below any real part (a PCB trace)
inline constexpr double max_component_ohm = 1e12;    ///< 1 TOhm
inline constexpr double min_component_farad = 1e-15; ///< a pad's stray capacitance
inline constexpr double max_component_farad = 1.0;   ///< 1 F

}  // namespace gyrochain
