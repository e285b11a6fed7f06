#!/usr/bin/env bash
# KiCad's own reader on the kicad-sch export (issue 27): Debian's KiCad 6.0 has no command-line
# schematic tool, so eeschema opens the file under Xvfb. A file KiCad parses opens as
# "NAME [NAME/] — Schematic Editor"; one it refuses leaves "[no schematic loaded]" and an "Error"
# window (both seen with a file carrying an unknown token). The window titles are read with
# xwininfo. With --shot PNG, the screen is saved too (docs/images/kicad_*.png).
# With --netlist XML, KiCad's own netlist of the file is saved: xdotool opens Tools > Generate
# BOM... and presses Generate, so eeschema writes its intermediate netlist (the XML its BOM
# generators read, NAME.xml beside the sheet); tests/check_kicad_sch.py --kicad-xml compares it
# with the file's nets. KiCad 6.0 asks to annotate first when a reference has no number: that
# fails here, since KiCad would renumber the sheet.
#
# With --spice CIR, KiCad's SPICE netlist of the file is saved: xdotool opens File > Export >
# Netlist..., picks the Spice tab, presses Export Netlist and takes the save dialog's name
# (NAME.cir beside the sheet); eeschema writes it with netlist_exporter_pspice, the code its
# simulator runs. The spice-subckt library the symbols name is exported beside the sheet first,
# and copied beside CIR; tests/check_kicad_spice.py runs the netlist in ngspice.
#
# With --sim CSV, KiCad's simulator itself runs the sheet and its plot's data is saved: xdotool
# opens Inspect > Simulator..., presses Run/Stop Simulation (the analysis is the sheet's ".ac"
# text, the simulator's own libngspice runs the netlist KiCad builds from the Spice_* fields),
# adds the output net's signal by name in Add Signals, and saves the plot with File > Save as .csv
# File (KiCad 6.0.11 writes one row per trace, ";"-separated, "%g": the frequencies, the gain in
# dB, the phase in degrees); tests/check_kicad_sim.py compares it with `gyrochain response`.
# --sim CSV --shot PNG saves the simulator's window too, after the plot is drawn.
#
# With --plot SVG, KiCad's own drawing of the sheet is saved: xdotool opens File > Plot... (the
# File menu's last item but one), picks SVG, unticks "Plot drawing sheet" and presses Plot All
# Pages at their places in KiCad 6.0's dialog; eeschema writes NAME.svg beside the sheet, each
# text line a <g class="stroked-text"> of its strokes; tests/check_kicad_sch.py --kicad-svg
# checks the drawn texts against the symbols and wires.
#
# Several of --netlist, --spice and --plot in one call run in one eeschema session, in that order,
# each mode's dialog closed before the next (tests/kicad_gui.sh: one start of KiCad a design
# instead of one a mode). Each output KiCad did not write is named, and the exit status is then 1.
# --sim runs alone: the BOM step's generator writes NAME.csv, the name the simulator's data takes,
# and the simulator's window stays over the editor.
#
# Each call has its own X display (xvfb-run -a retries the next number when one is taken) and its
# own HOME and XDG folders, so that calls run in parallel (CTest -j) without sharing KiCad's
# settings or lock files.
#
# usage: kicad_load.sh GYROCHAIN DESIGN.json [--shot PNG] [--netlist XML] [--spice CIR] [--sim CSV [--shot PNG]] [--plot SVG]
# Exit 77 (CTest SKIP_RETURN_CODE) when KiCad or Xvfb (or, for --netlist, --spice, --sim and --plot, xdotool) is missing:
# scripts/bootstrap --kicad.
set -euo pipefail
exe=$1 design=$2 shot= netlist= spice= sim= simshot= plot=
shift 2
last=
while [ $# -gt 0 ]; do
  if [ $# -lt 2 ]; then
    echo "kicad_load: error: $1 needs a file after it" >&2; exit 2
  fi
  case "$1" in
    --shot) if [ "$last" = --sim ]; then simshot=$2; else shot=$2; fi ;;
    --netlist) netlist=$2 ;;
    --spice) spice=$2 ;;
    --plot) plot=$2 ;;
    --sim) sim=$2 ;;
    *) echo "kicad_load: error: unknown option \"$1\" (--shot PNG, --netlist XML, --spice CIR, --sim CSV [--shot PNG] or --plot SVG)" >&2; exit 2 ;;
  esac
  last=$1
  shift 2
done
if [ -n "$sim" ] && [ -n "$netlist$spice$plot$shot" ]; then
  echo "kicad_load: error: --sim CSV [--shot PNG] runs alone, without --shot before it, --netlist, --spice or --plot" >&2
  exit 2
fi
tools="eeschema xvfb-run xwininfo"
[ -z "$netlist$spice$sim$plot" ] || tools="$tools xdotool"
for tool in $tools; do
  if ! command -v "$tool" >/dev/null; then
    echo "skipped: kicad not installed ($tool missing; scripts/bootstrap --kicad installs KiCad 6 and Xvfb)"
    exit 77
  fi
done
if [ -n "$shot$simshot" ] && ! command -v import >/dev/null; then
  echo "kicad_load: error: --shot needs ImageMagick's import (scripts/bootstrap --kicad)" >&2
  exit 2
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
name=$(basename "$design" .json)
"$exe" export "$design" --format kicad-sch --out "$tmp/$name.kicad_sch"
if [ -n "$spice$sim" ]; then  # the library the sheet's Spice_Lib_File fields name, beside it
  for lib in $(grep -o '"Spice_Lib_File" "[^"]*"' "$tmp/$name.kicad_sch" | cut -d'"' -f4 | sort -u); do
    "$exe" export "$design" --format spice-subckt --out "$tmp/$lib"
  done
fi
out=  # the output node, whose net KiCad names /NODE (a local label)
[ -z "$sim" ] || out=$("$exe" info "$design" --json | python3 -c 'import json, sys; print(json.load(sys.stdin)["output_node"])')
# A settings folder of its own, so KiCad's first-run dialogs do not open; the XDG folders too
# (KiCad reads $XDG_CONFIG_HOME before ~/.config, and keeps its lock files in $XDG_RUNTIME_DIR).
mkdir -p "$tmp/home/.config/kicad/6.0" "$tmp/home/.cache" "$tmp/home/.local/share" "$tmp/run"
chmod 700 "$tmp/run"
printf '(sym_lib_table\n)\n' >"$tmp/home/.config/kicad/6.0/sym-lib-table"
printf '(fp_lib_table\n)\n' >"$tmp/home/.config/kicad/6.0/fp-lib-table"
echo '{}' >"$tmp/home/.config/kicad/6.0/kicad_common.json"
cat >"$tmp/run.sh" <<'EOF'
cd "$1"
# The editor's window, focused, in $win.
focus_editor() {
  win=$(xdotool search --name "Schematic Editor" | head -n 1)
  xdotool windowfocus --sync "$win"; sleep 1
}
# Up to 30 s for a window named $1 to open, then its id in $dlg (empty when none opened).
wait_dialog() {
  for _ in $(seq 30); do sleep 1; xdotool search --name "$1" >/dev/null 2>&1 && break; done
  sleep 1
  dlg=$(xdotool search --name "$1" | head -n 1 || true)
}
# The last item of the editor's menu alt+$1, and up to 30 s for the window named $2 it opens ($dlg).
last_menu_item() {
  focus_editor
  xdotool key --window "$win" "alt+$1"; sleep 1
  xdotool key Up; sleep 0.5
  xdotool key Return
  wait_dialog "$2"
}
# The File menu, then the keys $2... (each after a pause), Return, and up to 30 s for the window
# named $1 it opens ($dlg).
file_menu_item() {
  focus_editor
  xdotool key --window "$win" alt+f; sleep 1
  name=$1
  shift
  for k in "$@"; do xdotool key "$k"; sleep 0.3; done
  sleep 0.2
  xdotool key Return
  wait_dialog "$name"
}
# The window named $1 closed by Escape (its Close or Cancel button), so that the next mode's menus
# open on the editor with nothing in front of it: focused, Escape, and up to 5 s for it to go, up
# to 6 times (on a loaded machine the focus can come after the key).
close_dialog() {
  for _ in $(seq 6); do
    d=$(xdotool search --name "$1" 2>/dev/null | head -n 1 || true)
    [ -n "$d" ] || return 0
    timeout 5 xdotool windowfocus --sync "$d" 2>/dev/null; sleep 0.5
    xdotool key Escape
    for _ in $(seq 5); do sleep 1; xdotool search --name "$1" >/dev/null 2>&1 || return 0; done
  done
}
eeschema "$2" >eeschema.log 2>&1 &
pid=$!
# Up to 90 s for the file to load (the machine may be loaded: the editor's window shows
# "[no schematic loaded]" while it reads), then a moment more to draw.
for _ in $(seq 90); do
  sleep 1
  xwininfo -root -tree >titles.txt 2>/dev/null || true
  if grep -qF "[$4/] — Schematic Editor\"" titles.txt || grep -q '"Error"' titles.txt; then break; fi
done
sleep 3
xwininfo -root -tree >titles.txt
if [ -n "$3" ]; then  # the editor's window, or the screen when it has no window of its own
  win=$(grep 'Schematic Editor"' titles.txt | head -n 1 | awk '{print $1}')
  import -window "${win:-root}" "$3"
fi
if [ -n "$5" ] && grep -qF "[$4/] — Schematic Editor\"" titles.txt; then
  # Tools > Generate BOM... (the menu's last item), then Generate (the dialog's default button).
  last_menu_item t "Bill of Material"
  if [ -n "$dlg" ]; then
    xdotool windowfocus "$dlg"; sleep 0.5
    xdotool key --window "$dlg" Return
    for _ in $(seq 60); do
      sleep 1
      test -s "$4.xml" && break
      xdotool search --name "Annotate Schematic" >/dev/null 2>&1 && break
    done
    sleep 1
  fi
  xwininfo -root -tree >titles.txt
  cp titles.txt titles_netlist.txt
  close_dialog "Bill of Material"
fi
if [ -n "$6" ] && grep -qF "[$4/] — Schematic Editor\"" titles.txt; then
  # File > Export > Netlist... (the File menu's eighth item, its submenu's second), the Spice tab,
  # Export Netlist, and the save dialog's own name (NAME.cir in the sheet's folder).
  file_menu_item "^Export Netlist$" Down Down Down Down Down Down Down Right Down
  if [ -n "$dlg" ]; then
    # The Spice tab and the Export Netlist button, where KiCad 6.0 draws them in the dialog.
    xdotool mousemove --window "$dlg" 295 18 click 1; sleep 1
    xdotool mousemove --window "$dlg" 480 219 click 1
    for _ in $(seq 30); do sleep 1; xdotool search --name "^Save Netlist File$" >/dev/null 2>&1 && break; done
    sleep 1
    xdotool key Return
    for _ in $(seq 60); do sleep 1; test -s "$4.cir" && break; done
    sleep 1
  fi
  xwininfo -root -tree >titles.txt
  close_dialog "^Export Netlist$"
fi
if [ -n "$7" ] && grep -qF "[$4/] — Schematic Editor\"" titles.txt; then
  # Inspect > Simulator... (the menu's last item). With no window manager the simulator opens at
  # 500x400 over the editor; it is made 1200x800 so its toolbar and menus sit where KiCad 6.0
  # draws them at that size.
  last_menu_item i "Spice Simulator$"
  if [ -n "$dlg" ]; then
    sim=$dlg
    xdotool windowsize "$sim" 1200 800; sleep 1
    xdotool windowfocus --sync "$sim"; sleep 0.5
    # Run/Stop Simulation, the toolbar's first button. Add Signals (the second) opens its dialog
    # (a window with no name) only once a run is done, so it is pressed until the dialog is there.
    xdotool mousemove --window "$sim" 75 45 click 1
    unnamed() { xwininfo -root -tree | grep -c 'has no name): ("eeschema"' || true; }
    before=$(unnamed) opened=
    for _ in $(seq 15); do
      sleep 2
      xdotool mousemove --window "$sim" 225 50 click 1; sleep 1
      if [ "$(unnamed)" -gt "$before" ]; then opened=1; break; fi
    done
    if [ -n "$opened" ]; then
      # Tab from the signal list to "Add signal by name"; Return adds the signal, Escape closes.
      xdotool key Tab; sleep 0.3
      xdotool type --delay 40 "V(/$8)"; sleep 0.5
      xdotool key Return; sleep 2
      xdotool key Escape; sleep 1
    fi
    xdotool windowfocus --sync "$sim"; sleep 0.5
    [ -z "$9" ] || import -window "$sim" "$9"
    # File > Save as .csv File (the File menu's sixth item), and the save dialog's name.
    xdotool mousemove --window "$sim" 19 12 click 1; sleep 1
    xdotool mousemove --window "$sim" 84 164 click 1
    wait_dialog "^Save Plot Data$"
    if [ -n "$dlg" ]; then
      xdotool key ctrl+a; sleep 0.3
      xdotool type --delay 20 "$1/$4.csv"; sleep 0.5
      xdotool key Return
      for _ in $(seq 30); do sleep 1; test -s "$4.csv" && break; done
      sleep 1
    fi
  fi
  xwininfo -root -tree >titles.txt
fi
if [ -n "${10}" ] && grep -qF "[$4/] — Schematic Editor\"" titles.txt; then
  # File > Plot... (the File menu's last item but one); in its dialog, SVG, "Plot drawing sheet"
  # unticked (the title block's texts are not the sheet's), Plot All Pages.
  file_menu_item "^Plot Schematic Options$" Up Up
  if [ -n "$dlg" ]; then
    xdotool mousemove --window "$dlg" 22 120 click 1; sleep 0.5
    xdotool mousemove --window "$dlg" 132 114 click 1; sleep 0.5
    xdotool mousemove --window "$dlg" 739 463 click 1
    for _ in $(seq 30); do sleep 1; test -s "$4.svg" && grep -q '</svg>' "$4.svg" && break; done
    sleep 1
  fi
  xwininfo -root -tree >titles.txt
fi
kill $pid 2>/dev/null || true
wait $pid 2>/dev/null || true
EOF
HOME="$tmp/home" XDG_CONFIG_HOME="$tmp/home/.config" XDG_CACHE_HOME="$tmp/home/.cache" \
  XDG_DATA_HOME="$tmp/home/.local/share" XDG_RUNTIME_DIR="$tmp/run" timeout 480 xvfb-run -a -s "-screen 0 1600x1000x24" bash "$tmp/run.sh" "$tmp" "$name.kicad_sch" \
  "${shot:+$(realpath -m "$shot")}" "$name" "$netlist" "$spice" "$sim" "$out" "${simshot:+$(realpath -m "$simshot")}" "$plot"
if grep -q '"Error"' "$tmp/titles.txt" || grep -q 'no schematic loaded' "$tmp/titles.txt"; then
  echo "kicad_load: KiCad refused $name.kicad_sch:"
  grep -o '"[^"]*"' "$tmp/titles.txt" | sort -u
  exit 1
fi
if ! grep -q "\"$name \[$name/\] — Schematic Editor\"" "$tmp/titles.txt"; then
  echo "kicad_load: no Schematic Editor window with $name.kicad_sch loaded; windows:"
  grep -o '"[^"]*"' "$tmp/titles.txt" | sort -u
  exit 1
fi
# KiCad's file $tmp/$name.$1 copied to $2 (and 0 returned); without it, $3 (what did not write
# it) and the windows, and 1 returned (missing set), so the outputs after it are still taken.
missing=
take() {
  if ! test -s "$tmp/$name.$1"; then
    echo "kicad_load: $3 ($name.$1); windows:"
    grep -o '"[^"]*"' "$tmp/titles.txt" | sort -u
    missing=1
    return 1
  fi
  cp "$tmp/$name.$1" "$2"
}
if [ -n "$netlist" ]; then
  if grep -q '"Annotate Schematic"' "$tmp/titles_netlist.txt"; then
    echo "kicad_load: KiCad asks to annotate $name.kicad_sch before its netlist: a reference has no number"
    missing=1
  elif take xml "$netlist" "eeschema wrote no netlist from Tools > Generate BOM"; then
    echo "kicad_load: KiCad's netlist of $name.kicad_sch in $netlist"
  fi
fi
if [ -n "$spice" ] && take cir "$spice" "eeschema wrote no SPICE netlist from File > Export > Netlist > Spice"; then
  for lib in $(grep -o '"Spice_Lib_File" "[^"]*"' "$tmp/$name.kicad_sch" | cut -d'"' -f4 | sort -u); do
    cp "$tmp/$lib" "$(dirname "$spice")/"
  done
  echo "kicad_load: KiCad's SPICE netlist of $name.kicad_sch in $spice"
fi
if [ -n "$plot" ] && take svg "$plot" "eeschema wrote no SVG from File > Plot"; then
  echo "kicad_load: KiCad's plot of $name.kicad_sch in $plot"
fi
if [ -n "$sim" ] && take csv "$sim" "KiCad's simulator saved no plot data from Inspect > Simulator"; then
  echo "kicad_load: KiCad's simulator's plot of $name.kicad_sch (V(/$out)) in $sim"
fi
[ -z "$missing" ] || exit 1
echo "kicad_load: KiCad $(dpkg-query -W -f='${Version}' kicad 2>/dev/null || echo '?') loaded $name.kicad_sch"
