// Rate profiles for the time simulation: constant, step, ramp, sine, chirp, segments, schedule.
#pragma once

#include <string>
#include <vector>

namespace gyrochain {

/// Kinds of rate profile (the "type" key of a profile file).
enum class ProfileKind { constant, step, ramp, sine, chirp, segments, schedule };

/// "constant", "step", "ramp", "sine", "chirp", "segments" or "schedule".
const char* to_string(ProfileKind kind);

/// The self-test pin a profile asserts (the part's ST1 or ST2 input), or none.
enum class SelfTestPin { none, st1, st2 };

/// "none", "st1" or "st2".
const char* to_string(SelfTestPin pin);

/// One piece of a "segments" profile: the rate moves linearly from start to end over duration.
struct Segment {
  double duration_s = 0.0;      ///< length of the segment (s)
  double start_rate_dps = 0.0;  ///< rate at the segment's start (deg/s)
  double end_rate_dps = 0.0;    ///< rate at its end (deg/s); equal to start for a hold
  SelfTestPin self_test = SelfTestPin::none;  ///< self-test pin asserted during the segment (Eq. 1.14)
};

/// One plateau of a rate-table schedule: the table steps to rate_dps, waits settle_s, then
/// takes `readings` readings interval_s apart, each the average over window_s.
struct Plateau {
  double rate_dps = 0.0;    ///< commanded table rate (deg/s)
  double settle_s = 10.0;   ///< wait after the step before the first reading (s)
  int readings = 10;        ///< number of readings on this plateau
  double interval_s = 1.0;  ///< time from one reading's start to the next (s)
  double window_s = 1.0;    ///< averaging window of each reading (s), <= interval_s
};

/// Time window of one reading: samples with start_s <= t < start_s + window_s are averaged.
struct ReadingWindow {
  int group = 0;          ///< plateau index, 1-based
  double rate_dps = 0.0;  ///< commanded rate of the plateau (deg/s)
  double start_s = 0.0;   ///< window start (s)
  double window_s = 0.0;  ///< window length (s)
};

/// A rate profile: commanded table rate versus time, and the ambient temperature.
/// Build one with load_profile / parse_profile or the quick constructors below; an existing
/// Profile is valid.
struct Profile {
  ProfileKind kind = ProfileKind::constant;
  std::string name;         ///< profile name (file stem by default)
  std::string description;  ///< free text
  double duration_s = 1.0;  ///< total length (s); derived for segments and schedule
  double rate_dps = 0.0;          ///< constant: the rate; step: the rate after the step (deg/s)
  double initial_rate_dps = 0.0;  ///< step and ramp: rate before the step / at ramp start (deg/s)
  double step_time_s = 0.0;       ///< step: time of the step (s)
  double ramp_dps_per_s = 0.0;    ///< ramp: slope (deg/s per s)
  double ramp_start_s = 0.0;      ///< ramp: time the ramp starts (s)
  double amplitude_dps = 0.0;     ///< sine, chirp: amplitude (deg/s)
  double offset_dps = 0.0;        ///< sine, chirp: mean rate (deg/s)
  double frequency_hz = 0.0;      ///< sine: frequency (Hz)
  double phase_deg = 0.0;         ///< sine: phase at t = 0 (deg)
  double start_hz = 0.0;          ///< chirp: start frequency (Hz)
  double stop_hz = 0.0;           ///< chirp: stop frequency (Hz)
  bool log_sweep = false;         ///< chirp: exponential sweep instead of linear
  std::vector<Segment> segments;  ///< segments: the pieces in order
  std::vector<Plateau> plateaus;  ///< schedule: the plateaus in order
  double temperature_start_c = 25.0;  ///< ambient temperature at t = 0 (deg C)
  double temperature_end_c = 25.0;    ///< at t = duration_s, linear in between (deg C)

  /// Commanded rate at time t_s (deg/s); constant beyond the ends (Eq. 4.1).
  double rate(double t_s) const;
  /// Ambient temperature at time t_s (deg C), linear from start to end.
  double temperature_c(double t_s) const;
  /// The self-test pin asserted at time t_s: the segment's that holds t_s (the boundary sample
  /// belongs to the later segment, as for rate), the last segment's beyond the end; none for
  /// the other kinds.
  SelfTestPin self_test(double t_s) const;
  /// True when some segment asserts a self-test pin.
  bool asserts_self_test() const;
  /// Reading windows of a schedule (empty for the other kinds), in time order.
  std::vector<ReadingWindow> reading_windows() const;
};

/// Read and validate a profile file (designs/profiles/README.md lists the keys).
/// @throws InputError naming the file and the JSON pointer of the bad value.
Profile load_profile(const std::string& path);

/// Parse and validate a profile from JSON text; `origin` names it in messages.
/// @throws InputError naming origin and the JSON pointer of the bad value.
Profile parse_profile(const std::string& text, const std::string& origin);

/// A constant rate (deg/s) for duration_s (s).
/// @throws InputError "rate_dps: ..." beyond +/-1e5 deg/s, "duration_s: ..." out of (0, 1e7] s.
Profile constant_profile(double rate_dps, double duration_s);
/// A step from 0 to rate_dps (deg/s) at t = 0 (the first sample is at rate 0), for duration_s (s).
/// @throws InputError "rate_dps: ..." or "duration_s: ..." as constant_profile.
Profile step_profile(double rate_dps, double duration_s);
/// A ramp from 0 at slope ramp_dps_per_s (deg/s per s) for duration_s (s).
/// @throws InputError "ramp_dps_per_s: ..." when the ramp ends beyond +/-1e5 deg/s, "duration_s: ...".
Profile ramp_profile(double ramp_dps_per_s, double duration_s);
/// A sine of amplitude_dps (deg/s) and frequency_hz (Hz) for duration_s (s).
/// @throws InputError "amplitude_dps: ...", "frequency_hz: ..." out of (0, 1e9] Hz, "duration_s: ...".
Profile sine_profile(double amplitude_dps, double frequency_hz, double duration_s);

}  // namespace gyrochain
