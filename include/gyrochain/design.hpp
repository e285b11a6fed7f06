// The design of a gyro output chain: the part, its internal and external components, stages.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gyrochain/error.hpp"
#include "gyrochain/eseries.hpp"

namespace gyrochain {

/// One component value with its tolerance.
struct Component {
  double value = 0.0;      ///< SI value (ohm or F)
  double tolerance = 0.0;  ///< relative half-width, e.g. 0.01 for +/-1 %
  std::string source;      ///< where the value comes from (datasheet, paper, user)
};

/// Rail the null-adjust resistor RNULL runs to from SUMJ.
enum class NullRail { gnd, supply };

/// "gnd" or "supply".
const char* to_string(NullRail rail);

/// A datasheet figure's min, typ and max columns, each absent where the sheet leaves it blank.
/// The columns are kept as printed (the ADXRS613 lists ST1 as -500 mV min, -1000 mV typ: the
/// min is the smallest magnitude), so min <= typ <= max is not implied.
struct Spread {
  std::optional<double> min, typ, max;
};

/// The self-test response (ST1, ST2 pins): a shift of RATEOUT at the part's nominal ROUT and
/// the part's reference VRATIO (V); it scales with ROUT'/ROUT (docs/theory.md Eq. 1.14).
struct SelfTest {
  Spread st1_v;        ///< RATEOUT shift with ST1 asserted (V)
  Spread st2_v;        ///< RATEOUT shift with ST2 asserted (V)
  std::string source;  ///< citation, with any disagreement of the sheet
};

/// The TEMP output: a ratiometric voltage with a Thevenin output resistance (Eq. 1.15).
struct TempOutput {
  Spread v_at_25c;            ///< VTEMP at 25 C, the part's reference VRATIO, no load (V)
  double v_per_k = 0.0;       ///< scale factor at 25 C (V/K)
  double r_out_ohm = 0.0;     ///< Thevenin output resistance (ohm): r_to_vs || r_to_gnd
  std::string source;
};

/// Kinds of element a design's `stages` (or a part file's `elements`) may add to the netlist.
enum class StageKind { resistor, capacitor, vsource, isource, vcvs, opamp };

/// An element appended to the chain's netlist by the design's `stages` or declared inside a part
/// by its file's `elements`.
struct StageElement {
  StageKind kind = StageKind::resistor;
  std::string name;                ///< unique element name (also the SPICE name)
  std::vector<std::string> nodes;  ///< R, C, V, I: {p, n}; vcvs: {p, n, cp, cn}; opamp: {in_p, in_n, out}
  double value = 0.0;              ///< ohm, F, V or A
  double rate_gain = 0.0;          ///< vsource, isource: added V (or A) per deg/s of the input rate ("rate_gain")
  double tolerance = 0.0;          ///< relative half-width
  double gain = 0.0;               ///< vcvs gain (V/V); opamp open-loop DC gain, 0 = ideal
  double gbw_hz = 0.0;             ///< opamp gain-bandwidth (Hz), 0 = no pole
  std::optional<double> swing_min_v;  ///< opamp: lowest output it can drive (V), if given
  std::optional<double> swing_max_v;  ///< opamp: highest output it can drive (V), if given
  std::string model;                  ///< opamp: the catalogue part (designs/opamps) that filled its figures, "" = none
  std::optional<double> cm_min_v;     ///< opamp: lowest input common mode (V), if given
  std::optional<double> cm_max_v;     ///< opamp: highest input common mode (V), if given
  std::optional<double> offset_v;     ///< opamp: input offset voltage bound (V), if given
  std::optional<double> noise_v_per_rthz;  ///< opamp: input voltage noise density (V/sqrt(Hz)), if given (Eq. 10.9)
  std::optional<double> offset_drift_v_per_k;  ///< opamp: offset drift bound (V/K), if given
  std::string source;                 ///< where its value comes from (the file's "source"), "" = none
};

/// A pin of the part and the chain node it is on (designs/README.md, "Topology"). The support
/// components attach to pins: CMID from CMID to ground, COUT and REXT between SUMJ and RATEOUT,
/// RNULL from SUMJ to its rail.
struct PartPin {
  std::string name;  ///< upper case: "RATEOUT", "SUMJ", "CMID"
  std::string node;  ///< the node it is on: "rateout", "sumj", "mid"
};

/// A support component of the part's datasheet application circuit (a charge-pump or decoupling
/// capacitor), or what to do with a pin that needs no part (the self-test inputs): the part
/// file's "support" (designs/README.md, "Support parts").
/// What a support part is: a capacitor (with a value), or a connection (what to do with a pin).
enum class SupportKind { capacitor, connection };

/// The part file's name of a support kind: "capacitor" or "connection".
const char* to_string(SupportKind kind);

struct SupportPart {
  std::string ref;                ///< e.g. "CCP12", "ST1"
  SupportKind kind = SupportKind::capacitor;
  double value = 0.0;             ///< F for a capacitor; 0 for a connection
  std::vector<std::string> pins;  ///< the part's pins it goes on, e.g. {"CP1", "CP2"}
  std::string role;               ///< what it does, or what to do with the pin
  std::string source;             ///< datasheet, page, table or figure
  std::optional<double> max_v;    ///< the voltage it must be rated for (V), where the file gives one
  std::string max_v_source;       ///< why
  std::optional<double> tolerance;  ///< a capacitor's relative half-width, where its sheet gives one
                                    ///< (the row's "tolerance_percent", cited in its "source")
};

/// One pin (or BGA ball) of the part's package, from its data sheet's pin table (designs/README.md,
/// "Pins"): the KiCad export's symbol has one pin per row.
struct PackagePin {
  std::string number;    ///< "1B", "7"
  std::string name;      ///< the sheet's mnemonic, "RATEOUT", "AVCC"
  std::string function;  ///< the sheet's description, one line
  std::string node;      ///< the chain node it is on ("rateout", "sumj", "mid", "gnd"), "" if none
  std::string source;       ///< the document that prints this ball, where not the table's own source
  std::string unconfirmed;  ///< why the ball is not confirmed (taken from a related part), "" = confirmed
};

/// The part's package and its pin table ("pins" in a part file).
struct PinTable {
  std::string package;           ///< "32-lead BGA_CAV, 7 mm x 7 mm"
  std::string source;            ///< where the table comes from
  std::vector<PackagePin> pins;  ///< in the sheet's order
};

/// Where the value of a row of the part's core comes from (designs/README.md, "Topology"): the
/// row's own component, a figure of the part, or a support component of the design.
enum class CoreValue {
  own,          ///< the row's component: the part file's "internal" entry or the row's own "value"
  half_rout,    ///< ROUT/2: the internal pole's model resistor of a part without CMID (Eq. 1.12)
  supply_v,     ///< the part's supply VS
  vref_v,       ///< the part's SUMJ reference VREF
  demodulator,  ///< the demodulator source's trim (Eq. 1.1), with its rate gain
  cmid,         ///< the design's CMID (a part without the CMID pin: the model's own, Eq. 1.12)
  cout,         ///< the design's COUT
  rext,         ///< the design's REXT; the row exists only when the design has one
  rnull         ///< the design's RNULL; only when the design has one
};

/// The core file's word for a value source: "internal", "half_rout", "supply_v", "vref_v",
/// "demodulator", "cmid", "cout", "rext" or "rnull"; a row with a number of its own is "own".
const char* to_string(CoreValue value);

/// What a row of the part's core is: a supply source, an element inside the part, or a
/// support component on its pins (designs/README.md, "Topology").
enum class CoreRole { supply, internal, support };

/// "supply", "internal" or "support".
const char* to_string(CoreRole role);

/// One element of the part's core circuit (the part file's "core", or the shipped default
/// core of its pins): what the chain's element table starts with.
struct CoreElement {
  std::string name;                ///< upper case, e.g. "RSEN1", "XAMP"
  StageKind kind = StageKind::resistor;  ///< resistor, capacitor, vsource or opamp
  /// R, C, V: {p, n}; opamp: {in_p, in_n, out}. A node of Part::core_rail_nodes stands for
  /// RNULL's rail (gnd or vs).
  std::vector<std::string> nodes;
  CoreValue value_from = CoreValue::own;
  bool from_internal = false;  ///< own value read from the part file's "internal" (key: lower-case name)
  Component component;         ///< own and half_rout: value (ohm, F or V), tolerance, source
  CoreRole role = CoreRole::internal;
  std::string set_name;        ///< its `--set` name ("part.rsen1", "cout"), "" = none
  /// Where the row was read: the part file (or the design holding the part) and its JSON pointer,
  /// or "the default core" and the row's pointer in it.
  Location where;
};

/// Data of the gyro part itself (designs/parts/*.json).
struct Part {
  std::string model;                      ///< e.g. "ADXRS150"
  std::string source;                     ///< citation of the part data
  double supply_v = 5.0;                  ///< supply VS (V)
  double vref_v = 2.5;                    ///< SUMJ reference VREF (V)
  double sensitivity_v_per_dps = 0.0125;  ///< S0, sensitivity with no REXT (V/(deg/s))
  double sensitivity_tolerance = 0.10;    ///< relative spread of S0 (part-to-part)
  double null_v = 2.5;                    ///< V_NULL0, unadjusted null (V)
  double null_tolerance_v = 0.3;          ///< part-to-part spread of the null (V, half-width)
  double output_min_v = 0.25;             ///< lowest linear output (V)
  double output_max_v = 4.75;             ///< highest linear output (V)
  double noise_density_dps_per_rthz = 0.05;  ///< one-sided rate noise ASD (deg/s/sqrt(Hz))
  double range_dps = 150.0;               ///< rated range, +/- (deg/s)
  double rate_limit_dps = 600.0;          ///< internal linear limit with range extension (deg/s)
  // Sensor non-idealities for the time simulation (docs/theory.md section 4); 0 = absent.
  double bias_instability_dps = 0.0;      ///< IEEE 952 B: the bias's ADEV floor is 0.664 B (deg/s), Eq. 4.8
  double bias_floor_tau_max_s = 1000.0;   ///< the floor holds up to this tau (s), Eq. 4.8
  double rate_random_walk_dps_per_rt_s = 0.0;  ///< rate random walk K (deg/s/sqrt(s)), Eq. 4.9
  double null_tempco_v_per_k = 0.0;       ///< null drift at the output, per K from 25 C (V/K), Eq. 4.7
  double sensitivity_tempco_percent_per_k = 0.0;  ///< sensitivity drift (%/K from 25 C), Eq. 4.7
  double null_tempco2_v_per_k2 = 0.0;     ///< second-order null drift, per K^2 from 25 C (V/K^2), Eq. 4.7
  double sensitivity_tempco2_percent_per_k2 = 0.0;  ///< second-order sensitivity drift (%/K^2 from 25 C), Eq. 4.7
  double nonlinearity_percent_fs = 0.0;   ///< best-fit-line nonlinearity over +/-range (% FS), Eq. 4.6
  // The ADXRS6xx output stage (designs/README.md, "Parts without CMID"; theory Eqs. 1.12-1.15).
  bool cmid_pin = true;                   ///< false: no CMID/RSEN pins; the internal pole models the demodulator filter
  double bandwidth_limit_hz = 0.0;        ///< the sheet's bandwidth limit, the internal pole when cmid_pin is false (Hz)
  bool ratiometric = false;               ///< null, sensitivity, swing, self-test and TEMP scale with VRATIO
  double vratio_ref_v = 0.0;              ///< VRATIO the part's figures are given at (V); ratiometric parts
  double vratio_min_v = 0.0;              ///< lowest VRATIO the sheet allows (V); 0 = not given
  double vratio_max_v = 0.0;              ///< highest VRATIO (V): the supply unless the file says otherwise
  std::optional<double> range_typ_dps;    ///< the sheet's typical range where it gives one (deg/s)
  std::optional<SelfTest> self_test;      ///< ST1/ST2 response, where the sheet gives it
  std::optional<TempOutput> temp_output;  ///< TEMP output, where the sheet gives it
  // The topology as data (designs/README.md, "Topology"); the part reader derives the pins from
  // cmid_pin when the file lists none.
  std::vector<PartPin> pins;              ///< the pins support components attach to
  /// The core circuit, in table order (the file's "core", else the shipped default for its pins).
  std::vector<CoreElement> core;
  std::string core_source;                ///< the core's "source": where its topology comes from
  /// The core's "rail_nodes": the nodes that stand for RNULL's rail, gnd or vs as the design's
  /// rnull.to says (a rail, not a node inside the part).
  std::vector<std::string> core_rail_nodes;
  /// The core's "closed_form": the datasheet figures (Eqs. 1.2-1.9) hold for it, so the chain
  /// has them when nothing else is added.
  bool core_closed_form = false;
  bool core_declared = false;             ///< the part file gave "core" (the design writer writes it back)
  std::vector<StageElement> elements;     ///< elements the part file adds inside the part ("elements")
  std::vector<SupportPart> support;       ///< the application circuit's support parts ("support"/"parts")
  std::string support_source;             ///< "support"/"source": the pages they come from
  std::string support_unconfirmed;        ///< "support"/"unconfirmed": why none are listed ("" = listed or no key)
  std::optional<PinTable> pin_table;      ///< the package's pins ("pins"), where the part file gives them
  /// The shipped part file's name ("adxrs620") when the part was read from designs/parts (found
  /// from any directory), with or without overrides; "" for an inline part or the user's own
  /// file. design_json then writes the name and only what differs from that file.
  std::string shipped_name;
  /// Whether the part has the pin named `pin` ("CMID", "RATEOUT", ...; its "pins"): what every
  /// reader of the topology asks, instead of cmid_pin, which only the part reader sets.
  bool has_pin(const std::string& pin) const;
  /// The core's row named `name` ("RSEN1"), or null.
  const CoreElement* find_core(const std::string& name) const;
  /// The support component that sets f_mid, the demodulator low-pass (docs/theory.md Eq. 1.3):
  /// the core's row valued "cmid" when the design supplies it on a pin (the ADXRS150's CMID);
  /// null when that capacitor is the model's own and f_mid the part's fixed internal pole at
  /// bandwidth_limit_hz (Eq. 1.12). What a reader of the topology asks instead of the pin.
  const CoreElement* external_mid_capacitor() const;
  /// The part's own component `name` of its core (RSEN1, RSEN2, ROUT: what the closed form reads).
  /// @throws InputError naming the part when its core has no such row with a value of its own.
  const Component& internal(const std::string& name) const;
  Component& internal(const std::string& name);
};

/// An ADC sampling the design's output (the "simulation"/"adc" section of a design).
struct AdcSpec {
  int bits = 12;                   ///< resolution (bits)
  double min_v = 0.0;              ///< input voltage of code 0 (V)
  double max_v = 5.0;              ///< input voltage of full scale, code 2^bits (V)
  double sample_rate_hz = 1000.0;  ///< conversion rate (Hz)
};

/// The rate table's own reference error (the "simulation"/"table" section of a design).
struct TableSpec {
  double rate_jitter_dps = 0.0;           ///< rms of the true rate about the commanded (deg/s)
  double jitter_correlation_s = 0.1;      ///< correlation time of that jitter (s)
  double photogate_resolution_dps = 0.0;  ///< quantum of the reported reference rate (deg/s)
};

/// Optional simulation settings of a design.
struct SimulationSpec {
  std::optional<AdcSpec> adc;  ///< ADC on the output, if any
  TableSpec table;             ///< rate-table reference error
};

/// The law a tolerance is drawn from in the Monte Carlo (docs/theory.md Eq. 7.12).
enum class DistributionKind { uniform, normal };

/// "uniform" or "normal".
const char* to_string(DistributionKind kind);

/// How one tolerance is read: uniform within +/- the tolerance, or normal with the tolerance
/// at k_sigma standard deviations (sigma = tolerance / k_sigma, Eq. 7.16).
struct Distribution {
  DistributionKind kind = DistributionKind::uniform;
  double k_sigma = 3.0;  ///< normal only: the tolerance is k_sigma standard deviations, in (0, 100]
};

/// The preferred-value series a design's resistors and capacitors were chosen from: the
/// requirements' "series" that `design` synthesized it with, which it writes into the file
/// (the design file's "series", docs/file-formats.md). The BOM names these series.
struct BomSeries {
  ESeries resistor = ESeries::e96;
  ESeries capacitor = ESeries::e12;
};

/// A complete design, as read from designs/*.json.
struct Design {
  std::string name;         ///< design name
  std::string description;  ///< free text
  std::string file;         ///< file it was read from ("" if parsed from text)
  Part part;                       ///< for a ratiometric part: its figures at vratio_v (Eq. 1.13)
  std::optional<double> vratio_v;  ///< VRATIO of a ratiometric part (V); absent otherwise
  /// The op-amp stages' supply (V; they run from 0 V and this): "opamp_supply_v", absent = the
  /// part's supply VS (opamp_supply_v_of). Apart from VRATIO: an ADXRS6xx at VRATIO 3.3 V still
  /// has its 5 V AVCC, and so has the board.
  std::optional<double> opamp_supply_v;
  Component cmid;                  ///< external CMID (F); for a part without CMID the model's internal capacitor (Eq. 1.12)
  Component cout;                  ///< external COUT (F)
  std::optional<Component> rext;   ///< optional REXT, RATEOUT to SUMJ (ohm)
  std::optional<Component> rnull;  ///< optional RNULL, SUMJ to rnull_to (ohm)
  NullRail rnull_to = NullRail::gnd;
  std::vector<StageElement> stages;
  std::string output = "rateout";  ///< node whose voltage is the chain's output
  SimulationSpec simulation;       ///< ADC and rate-table settings for `simulate`
  /// The design file's "distributions": upper-case varied-quantity name (S0, VNULL0, RSEN1, ...,
  /// COUT, a stage element's name) or "*" (every quantity not named) to its law. Empty: all uniform.
  std::map<std::string, Distribution> distributions;
  /// The series asked for (the file's "series"); absent in a design not made by `design`: then each
  /// part's series is its tolerance's.
  std::optional<BomSeries> series;
};

/// The supply the design's op-amp stages run from (V): its opamp_supply_v, else the part's VS.
double opamp_supply_v_of(const Design& design);

/// Read and validate a design file. A "part": "NAME" reference is looked up as
/// parts/NAME.json beside the design, then in the parts directories given.
/// @throws InputError naming the file and the JSON pointer of the bad value.
Design load_design(const std::string& path, const std::vector<std::string>& part_dirs = {});

/// The model capacitor of a part without a CMID pin (cmid_pin false): the one that puts
/// (RSEN1 || RSEN2) C at the part's bandwidth_limit_hz, docs/theory.md Eq. 1.12. Tolerance 0.
Component internal_cmid(const Part& part);

/// A shipped data file, `relative` to the designs/ folder (for example
/// "profiles/paper_table1.json"): looked up beside the design file, in its parent folder, then in
/// the source tree's and the installed designs/ folder, as part files are. Empty when none holds it.
std::string find_shipped_file(const std::string& relative, const std::string& design_file);

/// Parse and validate a design from JSON text; `origin` names it in messages and its directory
/// is where part references are looked up.
/// @throws InputError naming origin and the JSON pointer of the bad value.
Design parse_design(const std::string& text, const std::string& origin,
                    const std::vector<std::string>& part_dirs = {});

/// The design as design-file JSON text (designs/README.md), exact: parse_design of the text gives
/// back the same values, bit for bit. A shipped part (Part::shipped_name) is written as its name,
/// or as {"base": NAME, ...} with the keys that differ from its file; any other part in full.
std::string design_json(const Design& design);

/// One change to a design, `NAME=VALUE` as the CLI's `--set` takes it (designs/README.md,
/// "Overrides"): NAME is cmid, cout, rext or rnull (optionally .tolerance_percent or .source),
/// rnull.to, output, an element's table name (RAA, part.rz; optionally .KEY), adc.KEY, table.KEY or part.KEY;
/// VALUE is a number with engineering suffixes ("27n", "1.2M"), a word ("supply"), or "none"
/// (removes an optional item such as rext).
struct DesignOverride {
  std::string name;   ///< e.g. "cout", "RAA.tolerance_percent", "adc.bits"
  std::string value;  ///< e.g. "27n", "supply", "none"
};

/// Split "NAME=VALUE". @throws InputError("set", ...) when there is no '=' or either side is empty.
DesignOverride parse_override(const std::string& text);

/// Read a design file and apply `overrides`, in order, to its JSON as a merge patch before it is
/// validated, so every check and message is the loader's. The file is first validated as it is
/// (errors name the file); an error the overrides cause is InputError("set", "NAME=VALUE: /pointer:
/// what"), naming the override and the key. An unknown NAME gets the list of names allowed.
/// @throws InputError as described.
Design load_design_with(const std::string& path, const std::vector<DesignOverride>& overrides,
                        const std::vector<std::string>& part_dirs = {});

/// The design file's JSON text with `overrides` applied (what load_design_with validates).
/// @throws InputError as load_design_with.
std::string apply_overrides(const std::string& text, const std::string& origin,
                            const std::vector<DesignOverride>& overrides);

/// Warnings for component values orders of magnitude from their usual range (designs/README.md,
/// "Usual values"), such as "22u" typed for "22n": CMID, COUT, REXT, RNULL and stage R and C.
std::vector<std::string> unusual_values(const Design& design);

}  // namespace gyrochain
