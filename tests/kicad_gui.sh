#!/usr/bin/env bash
# KiCad's own code on one design's kicad-sch export (issue 27), in one eeschema session
# (tests/kicad_load.sh --netlist --spice --plot: one start of KiCad instead of three, after which
# it checks that KiCad opened the file), then the check of each output. Every check runs, whichever failed
# before it, and each failure is named by its mode (kicad_netlist, kicad_spice, kicad_plot) and
# design. (The simulator, kicad_sim, runs in a session of its own: tests/cli_export.cmake.)
# - kicad_netlist: eeschema's intermediate XML netlist (Tools > Generate BOM): no reference
#   renumbered, every pin on the net the file gives it (check_kicad_sch.py --kicad-xml).
# - kicad_spice: its SPICE netlist (File > Export > Netlist > Spice) runs in ngspice with the
#   spice-subckt library and gives info's null and response's gain and phase (check_kicad_spice.py).
# - kicad_plot: its SVG plot (File > Plot): every drawn text line within its box and clear of the
#   symbols and wires it does not belong to (check_kicad_sch.py --kicad-svg).
# KiCad refusing the file fails the test too (kicad_load.sh's "KiCad refused" line).
#
# usage: kicad_gui.sh GYROCHAIN DESIGN.json OUTDIR   (the outputs are kept in OUTDIR)
# Exit 77 (CTest SKIP_RETURN_CODE) when KiCad, Xvfb or xdotool is missing (scripts/bootstrap --kicad).
set -uo pipefail
if [ $# -ne 3 ]; then
  echo "usage: kicad_gui.sh GYROCHAIN DESIGN.json OUTDIR" >&2
  exit 2
fi
exe=$1 design=$2 dir=$3
here=$(cd "$(dirname "$0")" && pwd)
stem=$(basename "$design" .json)
xml=$dir/kicad_netlist_$stem.xml cir=$dir/kicad_spice_$stem/$stem.cir svg=$dir/kicad_plot_$stem.svg
mkdir -p "$dir/kicad_spice_$stem" || exit 2
rm -f "$xml" "$cir" "$svg"  # an earlier run's output is not this run's
"$here/kicad_load.sh" "$exe" "$design" --netlist "$xml" --spice "$cir" --plot "$svg"
load=$?
[ "$load" -eq 77 ] && exit 77
failed=
# check MODE OUTPUT CHECKER ARGS...: CHECKER on OUTPUT, or MODE failed when KiCad did not write it.
check() {
  local mode=$1 out=$2
  shift 2
  if [ ! -s "$out" ]; then
    echo "kicad_gui: FAILED $mode.$stem: KiCad wrote no $(basename "$out") (kicad_load above)"
    failed="$failed $mode"
  elif /usr/bin/python3 "$@"; then
    echo "kicad_gui: passed $mode.$stem"
  else
    echo "kicad_gui: FAILED $mode.$stem: $(basename "$1") on $(basename "$out") (above)"
    failed="$failed $mode"
  fi
}
check kicad_netlist "$xml" "$here/check_kicad_sch.py" "$exe" --kicad-xml "$xml" "$design"
check kicad_spice "$cir" "$here/check_kicad_spice.py" "$exe" "$design" "$cir"
check kicad_plot "$svg" "$here/check_kicad_sch.py" "$exe" --kicad-svg "$svg" "$design"
if [ "$load" -ne 0 ] || [ -n "$failed" ]; then
  echo "kicad_gui: $stem failed:${failed:- the session (kicad_load above)}"
  exit 1
fi
echo "kicad_gui: $stem passed all three"
