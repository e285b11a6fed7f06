// The simulation trace as CSV text: time_s,rate_true_dps,rate_ref_dps,output_v[,adc_code][,temperature_c[,temp_v]][,self_test].
#pragma once

#include <functional>
#include <string>
#include <string_view>

#include "gyrochain/simulate.hpp"

namespace gyrochain {

/// The trace as CSV: time_s,rate_true_dps,rate_ref_dps,output_v[,adc_code][,temperature_c[,temp_v]][,self_test], shortest round-trip
/// numbers (the adc_code column only when the trace has ADC codes; temperature_c and temp_v only
/// when the trace has them: a profile away from 25 C, and a part with a TEMP output for temp_v;
/// self_test, 0 none, 1 ST1, 2 ST2, only when the profile asserts a self-test pin).
std::string trace_csv(const Trace& trace);

/// The same CSV text as trace_csv, handed to `sink` in pieces of at most about 256 KiB (one
/// reused buffer, so a long trace is streamed without holding its text). Exceptions thrown by
/// the sink propagate.
void write_trace_csv(const Trace& trace, const std::function<void(std::string_view)>& sink);

}  // namespace gyrochain
