#!/usr/bin/env python3
"""No analysis rebuilds a netlist or a state space from a Design (issue 25): every netlist and state
space an analysis uses comes from make_chain (src/chain.cpp), which derives them once. Two rules,
each failure naming the file and line:

1. A call of build_netlist(, chain_state_space( or the solver's state_space( outside these files:
  src/chain.cpp               make_chain and the element table's netlist
  src/transfer.cpp            chain_state_space's definition (kept for the tests' own circuits)
  src/statespace*.cpp         the solver itself
  src/tolerance.cpp           the Monte Carlo's trial path (speed code: a trial re-solves its values)

2. make_chain( from a Design only at an entry point, each exactly as often as ENTRY_POINTS says
   (a file that makes fewer fails too, so that the count is lowered and a new call cannot slip in
   under a stale one): a CLI command, the page's bindings, the Python module, the report, a
   request of the presentation layer, and the candidate loops of the calculators and the
   synthesis (each candidate value is another board, so another chain). Every analysis takes a
   const Chain& (the library has no Design-taking overload of one), and an export format takes
   the request's chain (ExportRequest::chain), so a second derivation of the same design is a
   second make_chain( in one of these files, or one anywhere else.

usage: check_chain_rule.py [ROOT]   (ROOT: the project directory, default .)
"""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
allowed = {"src/chain.cpp", "src/transfer.cpp", "src/tolerance.cpp"}
# file: (the make_chain( calls it makes, why it derives a chain)
ENTRY_POINTS = {
    "src/cli/cmd_allan.cpp": (1, "chain_of: --design with its --set changes (the volts and poles), or --response"),
    "src/cli/cmd_calibrate.cpp": (1, "the --design chain: the log's settling and the null"),
    "src/cli/cmd_export.cpp": (1, "the design's chain, which every format reads (ExportRequest::chain)"),
    "src/cli/cmd_info.cpp": (1, "the design's chain"),
    "src/cli/cmd_response.cpp": (1, "the design's chain"),
    "src/cli/cmd_simulate.cpp": (1, "the design's chain"),
    "src/cli/cmd_spice.cpp": (1, "the design's chain"),
    "src/cli/cmd_step.cpp": (1, "the design's chain"),
    "src/cli/cmd_tolerance.cpp": (1, "the design's chain"),
    "src/web/bindings.cpp": (1, "chain_of: the last design text's chain"),
    "src/python/gyrochain_module.cpp": (6, "one per module function that takes a design"),
    "src/report.cpp": (1, "Report::chain"),
    "src/present/requests.cpp": (1, "the range request's chain (cmd_range and the page)"),
    "src/designer.cpp": (11, "the calculators: one chain per candidate RNULL or REXT, the limits C -> 0, and the COUT "
                             "solver's first point (its later points and the series candidates by with_cout)"),
    "src/synthesis_filter.cpp": (3, "the synthesis: one chain per candidate cutoff, and the bare chain's lag"),
    "src/synthesis_pass.cpp": (1, "Synthesis::chain, the pass's design"),
    "src/requirements.cpp": (1, "check_requirements on a design with the requirements' ADC (another board)"),
    "src/error_budget.cpp": (1, "an op-amp's offset as a source in its input (another circuit, Eq. 10.6)"),
}
# A free call (not a member's .state_space()), the name not part of a longer one.
call = re.compile(r"(?<![\w.>:])(?:gyrochain::)?(build_netlist|chain_state_space|state_space)\s*\(")
chain_call = re.compile(r"(?<![\w.>:])(?:gyrochain::)?make_chain\s*\(")
fail = []
files = sorted(p for p in (root / "src").rglob("*") if p.suffix in (".cpp", ".hpp", ".h"))
if not files:
    sys.exit(f"check_chain_rule: no sources under {root / 'src'}")
for path in files:
    rel = path.relative_to(root).as_posix()
    lines = [line.split("//", 1)[0] for line in path.read_text(encoding="utf-8").splitlines()]
    if not (rel in allowed or re.fullmatch(r"src/statespace[\w]*\.cpp", rel)):
        for n, code in enumerate(lines, 1):
            if m := call.search(code):
                fail.append(f"{rel}:{n}: {m.group(1)}( outside make_chain: take the chain's netlist(), "
                            "state_space() or transfer() (make_chain(design), src/chain.cpp)")
    if rel == "src/chain.cpp":
        continue
    calls = [n for n, code in enumerate(lines, 1) for _ in chain_call.finditer(code)]
    most, why = ENTRY_POINTS.get(rel, (0, ""))
    if len(calls) > most:
        where = f"an entry point that derives {most} ({why})" if most else "not an entry point"
        for n in calls[most:] if most else calls:
            fail.append(f"{rel}:{n}: make_chain( from a Design ({len(calls)} in this file; {where}): take the "
                        "caller's const Chain& instead (tests/check_chain_rule.py, ENTRY_POINTS)")
    elif len(calls) < most:
        fail.append(f"{rel}: {len(calls)} make_chain( where ENTRY_POINTS allows {most} ({why}): lower its count "
                    "in tests/check_chain_rule.py")
for f in fail:
    print(f)
sys.exit(1 if fail else 0)
