#!/usr/bin/env python3
"""The kicad-sch export (issue 27) on every shipped design, without KiCad:

1. a strict S-expression parse (balanced, every string closed, one top-level list, no stray atom);
2. the KiCad 6 file's shape: (kicad_sch (version 20211123) ...), every placed symbol's lib_id in
   lib_symbols, each with Reference, Value and Footprint fields and one (pin ...) per library pin;
   the gyro's symbol carries the part file's pin table (every number and name);
3. the nets: connectivity worked out from the file alone (wires join at their ends, pins at their
   ends, labels name what they touch), with no wire end or pin end in the middle of a wire (so any
   reader joins them as this one does), equal to the chain's netlist (the `spice` deck's element
   lines): each component's pins are on the nodes the netlist gives that element, and the gyro's
   RATEOUT, SUMJ, CMID and ground pins on rateout, sumj, mid and gnd;
4. the sheet simulates (check_spice): the netlist KiCad 6 writes from the symbols' Spice_* fields,
   with the spice-subckt export as its Spice_Lib_File, gives in ngspice the `spice` deck's AC
   response at the output.

A source the rate drives (a stage's "rate_gain") must be its spice-subckt subcircuit, with the rate
inside: a DC primitive there would miss its share of the response (tests/data/adxrs150_rate_source.json).

7. every text is clear of what it does not belong to: each shown field, sheet text and label,
   boxed as KiCad 6 draws it in its stroke font (check_text_clear), meets no other text, no symbol
   body or pin but its own symbol's, and no wire but its own net's.

8. no wire runs along or through a symbol's body (the box of its lib_symbols graphics: rectangles,
   polylines, circles; its pins are not its body): a wire that meets a body's box, edge included,
   is allowed only where it ends on one of that symbol's own pin ends and meets the box at that
   point alone (check_wires_clear).

5. with --kicad-xml, KiCad's own reading agrees: the netlist eeschema wrote from the same export
   (tests/kicad_load.sh --netlist) has its symbols, unrenamed, and every pin on the same net.

6. the simulation command: one sheet text starting with "." (KiCad 6 takes it as a directive and
   its simulator runs the first analysis among them), ".ac dec N F1 F2", whose frequencies are
   `gyrochain response`'s default sweep, so the simulator's plot is response's table
   (tests/check_kicad_sim.py compares the two in KiCad itself).

usage: check_kicad_sch.py GYROCHAIN [DESIGN.json ...]   (run from the project directory; default:
       every shipped design)
       check_kicad_sch.py GYROCHAIN --kicad-xml NETLIST.xml DESIGN.json
       check_kicad_sch.py GYROCHAIN --kicad-svg PLOT.svg DESIGN.json   (7. on KiCad's own plot)
       check_kicad_sch.py GYROCHAIN --sheet FILE.kicad_sch DESIGN.json  (FILE, not a fresh export)
"""
import glob
import json
import math
import re
import subprocess
import sys


class ParseError(Exception):
    pass


def parse(text):
    """The file as nested lists of atoms (str) and quoted strings (marked by a Q wrapper)."""
    pos, n = 0, len(text)
    stack, top = [], []

    def atom_end(i):
        while i < n and text[i] not in ' \t\r\n()"':
            i += 1
        return i

    cur = top
    while pos < n:
        c = text[pos]
        if c in ' \t\r\n':
            pos += 1
        elif c == '(':
            new = []
            cur.append(new)
            stack.append(cur)
            cur = new
            pos += 1
        elif c == ')':
            if not stack:
                raise ParseError(f"offset {pos}: ')' closes nothing")
            cur = stack.pop()
            pos += 1
        elif c == '"':
            i, s = pos + 1, []
            while True:
                if i >= n:
                    raise ParseError(f"offset {pos}: string never closed")
                if text[i] == '\\':
                    if i + 1 >= n:
                        raise ParseError(f"offset {i}: escape at the end")
                    s.append({'n': '\n', '"': '"', '\\': '\\'}.get(text[i + 1], text[i + 1]))
                    i += 2
                elif text[i] == '"':
                    break
                elif text[i] == '\n':
                    raise ParseError(f"offset {pos}: newline inside a string")
                else:
                    s.append(text[i])
                    i += 1
            cur.append(Q(''.join(s)))
            pos = i + 1
        else:
            e = atom_end(pos)
            cur.append(text[pos:e])
            pos = e
    if stack:
        raise ParseError("unbalanced: a '(' is never closed")
    if len(top) != 1 or not isinstance(top[0], list):
        raise ParseError(f"{len(top)} top-level items (one list expected)")
    return top[0]


class Q(str):
    """A quoted string."""


def heads(node, name):
    return [x for x in node if isinstance(x, list) and x and x[0] == name]


def one(node, name):
    h = heads(node, name)
    if len(h) != 1:
        raise ParseError(f"({node[0]} ...) has {len(h)} ({name} ...)")
    return h[0]


def fnum(s):
    return round(float(s) * 1e4)  # integer 1e-4 mm units, as KiCad stores positions


def check(exe, path, design, fail, spice_lib=True, kicad_xml=None, plotted=None):
    text = open(path, encoding="utf-8").read()
    try:
        root = parse(text)
    except ParseError as e:
        fail.append(f"{path}: not an S-expression: {e}")
        return
    where = f"{path} ({design})"
    if root[0] != "kicad_sch" or one(root, "version")[1] != "20211123":
        fail.append(f"{where}: not a KiCad 6.0 schematic (kicad_sch, version 20211123)")
        return
    libs = {s[1]: s for s in one(root, "lib_symbols")[1:] if isinstance(s, list) and s[0] == "symbol"}

    def lib_pins(sym):
        out = []
        for unit in heads(sym, "symbol"):
            for p in heads(unit, "pin"):
                at = one(p, "at")
                out.append((one(p, "number")[1], one(p, "name")[1], fnum(at[1]), fnum(at[2])))
        return out

    points = {}  # (x, y) -> list of what ends there: ("pin", ref, number) | ("label", name) | ("wire", i)
    placed = {}
    for s in heads(root, "symbol"):
        lib_id = one(s, "lib_id")[1]
        if lib_id not in libs:
            fail.append(f"{where}: symbol {lib_id} is not in lib_symbols")
            continue
        props = {p[1]: p[2] for p in heads(s, "property")}
        for f in ("Reference", "Value", "Footprint"):
            if f not in props:
                fail.append(f"{where}: a {lib_id} has no {f} field")
        ref = props.get("Reference", "?")
        at = one(s, "at")
        sx, sy, ang = fnum(at[1]), fnum(at[2]), int(at[3]) if len(at) > 3 else 0
        lp = lib_pins(libs[lib_id])
        listed = sorted(p[1] for p in heads(s, "pin"))
        if listed != sorted(p[0] for p in lp):
            fail.append(f"{where}: {ref} lists pins {listed}, its symbol has {sorted(p[0] for p in lp)}")
        placed[ref] = (lib_id, props, lp)
        c, si = round(math.cos(math.radians(ang))), round(math.sin(math.radians(ang)))
        for number, name, px, py in lp:
            # Library y points up, the sheet's down; a symbol turned by ang (counter-clockwise).
            rx, ry = px * c - py * si, px * si + py * c
            points.setdefault((sx + rx, sy - ry), []).append(("pin", ref, number, name))
    wires = []
    for i, w in enumerate(heads(root, "wire")):
        pts = [(fnum(p[1]), fnum(p[2])) for p in heads(one(w, "pts"), "xy")]
        if len(pts) != 2 or (pts[0][0] != pts[1][0] and pts[0][1] != pts[1][1]):
            fail.append(f"{where}: wire {i} is not one horizontal or vertical segment: {pts}")
            continue
        wires.append(pts)
        for p in pts:
            points.setdefault(p, []).append(("wire", i))
    for lb in heads(root, "label") + heads(root, "global_label"):
        at = one(lb, "at")
        points.setdefault((fnum(at[1]), fnum(at[2])), []).append(("label", lb[1]))
    # Nothing may end inside a wire: every joint is at wire ends.
    for (x, y), items in points.items():
        for a, b in wires:
            inside = (a[0] == b[0] == x and min(a[1], b[1]) < y < max(a[1], b[1])) or \
                     (a[1] == b[1] == y and min(a[0], b[0]) < x < max(a[0], b[0]))
            if inside:
                fail.append(f"{where}: {items[0]} at ({x / 1e4}, {y / 1e4}) ends inside a wire {a}-{b}")
    # Union-find over points: a wire joins its ends; a label names its point.
    parent = {p: p for p in points}

    def find(p):
        while parent[p] != p:
            parent[p] = parent[parent[p]]
            p = parent[p]
        return p

    for a, b in wires:
        parent[find(a)] = find(b)
    names = {}
    global_names = {g[1] for g in heads(root, "global_label")}
    for p, items in points.items():
        for it in items:
            if it[0] == "label":
                names.setdefault(it[1], set()).add(find(p))
    for n, roots in names.items():
        roots = list(roots)
        for r in roots[1:]:
            parent[find(r)] = find(roots[0])
    net_name = {}
    for n, roots in names.items():
        for r in roots:
            if find(r) in net_name and net_name[find(r)] != n:
                fail.append(f"{where}: nets {net_name[find(r)]} and {n} are joined")
            net_name[find(r)] = n
    pin_net = {}
    for p, items in points.items():
        for it in items:
            if it[0] == "pin":
                pin_net[(it[1], it[2])] = net_name.get(find(p))
    # The chain's netlist: the spice deck's element lines (gnd is gnd_0v there, node 0 is vref).
    deck = subprocess.run([exe, "spice", design], check=True, capture_output=True, text=True).stdout
    lines = {}
    for ln in deck.splitlines():
        t = ln.split()
        if t and not ln.startswith(("*", ".")):
            lines[t[0].upper()] = [{"gnd_0v": "gnd", "0": "vref"}.get(x, x) for x in t[1:]]

    def spice(letter, ref):
        return lines.get(ref.upper() if ref[0].upper() == letter else letter + ref.upper())

    expected = {}
    for ref, (lib_id, props, lp) in placed.items():
        kind = lib_id.split(":")[1]
        if ref == "U1":
            continue
        # KiCad's reference ends in a number (else KiCad renumbers it); the design's designator,
        # which the netlist uses, is the Designator field.
        if not re.search(r"\d$", ref):
            fail.append(f"{where}: reference {ref} is unannotated to KiCad (no number at its end)")
        if not ref.startswith(props.get("Designator", "")):
            fail.append(f"{where}: reference {ref} is not its designator {props.get('Designator')} numbered")
        ref = props.get("Designator", ref)
        if kind in ("R", "C"):
            t = spice(kind, ref)
            want = t[:2] if t else None
        elif kind in ("V", "I"):
            t, e = spice(kind, ref), lines.get(("E" if kind == "V" else "G") + ref.upper())
            want = ([e[0], t[1]] if kind == "V" else t[:2]) if e else (t[:2] if t else None)
        elif kind == "OPAMP":
            t, o = spice("E", ref), lines.get("E" + ref.upper() + "_O")
            want = [t[2], t[3], o[0] if o else t[0]] if t else None
        else:
            t = spice("E", ref)
            want = t[:4] if t else None
        if want is None:
            fail.append(f"{where}: {ref} is in the schematic, not in the chain's netlist")
            continue
        got = [pin_net.get((props["Reference"], p[0])) for p in lp]
        if got != want:
            fail.append(f"{where}: {ref} pins on {got}, the netlist has {want}")
        expected.update({n: True for n in want})
    # The gyro: its chain pins on their nodes, the others on no net; the pin table complete.
    gyro = placed.get("U1")
    if not gyro:
        fail.append(f"{where}: no gyro symbol U1")
        return
    part = json.load(open(design, encoding="utf-8"))["part"]
    part = json.load(open(f"designs/parts/{part}.json", encoding="utf-8")) if isinstance(part, str) else part
    table = part.get("pins", {}).get("table", [])
    if sorted((p[0], p[1]) for p in gyro[2]) != sorted((p["number"], p["name"]) for p in table):
        fail.append(f"{where}: the gyro's pins are not the part file's pin table")
    for p in table:
        got = pin_net.get(("U1", p["number"]))
        if "vs" in expected and p["name"] == "AVCC" and not p.get("node"):
            p = dict(p, node="vs")  # RNULL to the supply: the supply pins are on vs (docs/file-formats.md)
        if got != p.get("node"):
            fail.append(f"{where}: gyro pin {p['number']} {p['name']} on net {got}, the part file says {p.get('node')}")
        if p.get("node"):
            expected[p["node"]] = True
    if set(n for n in net_name.values()) != set(expected):
        fail.append(f"{where}: nets {sorted(set(net_name.values()))}, the netlist's {sorted(expected)}")
    check_directive(exe, design, where, root, fail)
    check_wires_clear(root, where, libs, fail)
    check_text_clear(root, where, libs, find, net_name, fail, plotted)
    if kicad_xml:
        check_kicad_netlist(kicad_xml, where, placed, pin_net, fail)
    if spice_lib:
        check_spice(exe, design, where, placed, pin_net, global_names, spice_lib, fail)


def symbol_geometry(s, lib, num):
    """A placed symbol's graphics on the sheet, its coordinates read by `num` (fnum: 1e-4 mm
    integers; float: mm): the box (x0, y0, x1, y1) of its body (its lib_symbols rectangles,
    polylines and circles, turned and moved as placed; library y up, the sheet's down), None when it
    has none, and its pins as (number, end, other end), the end being where a wire connects."""
    at = one(s, "at")
    sx, sy, ang = num(at[1]), num(at[2]), int(at[3]) if len(at) > 3 else 0
    c, si = round(math.cos(math.radians(ang))), round(math.sin(math.radians(ang)))

    def place(px, py):  # library point (y up) -> sheet
        return sx + px * c - py * si, sy - (px * si + py * c)

    pts, pins = [], []
    for unit in heads(lib, "symbol"):
        for g in unit[1:]:
            if not isinstance(g, list):
                continue
            if g[0] == "rectangle":
                pts += [place(num(one(g, k)[1]), num(one(g, k)[2])) for k in ("start", "end")]
            elif g[0] == "polyline":
                pts += [place(num(xy[1]), num(xy[2])) for xy in heads(one(g, "pts"), "xy")]
            elif g[0] == "circle":
                cx, cy, r = num(one(g, "center")[1]), num(one(g, "center")[2]), num(one(g, "radius")[1])
                pts += [place(cx - r, cy - r), place(cx + r, cy + r)]
            elif g[0] == "pin":
                pa = one(g, "at")
                px, py, pang, length = num(pa[1]), num(pa[2]), int(pa[3]), num(one(g, "length")[1])
                qx = px + length * round(math.cos(math.radians(pang)))
                qy = py + length * round(math.sin(math.radians(pang)))
                pins.append((one(g, "number")[1], place(px, py), place(qx, qy)))
    box = (min(p[0] for p in pts), min(p[1] for p in pts), max(p[0] for p in pts), max(p[1] for p in pts)) if pts else None
    return box, pins


def check_wires_clear(root, where, libs, fail):
    """8. Every wire (one horizontal or vertical segment) against every symbol's body box: where
    they meet (edges included), the meeting must be a single point that is both an end of the
    wire and one of that symbol's pin ends; a wire along an edge or through the box fails."""
    bodies = []
    for s in heads(root, "symbol"):
        lib = libs.get(one(s, "lib_id")[1])
        if lib is None:
            continue
        box, pins = symbol_geometry(s, lib, fnum)
        if box:
            bodies.append(({p[1]: p[2] for p in heads(s, "property")}.get("Reference", "?"), box, {p[1] for p in pins}))
    for w in heads(root, "wire"):
        pts = [(fnum(p[1]), fnum(p[2])) for p in heads(one(w, "pts"), "xy")]
        if len(pts) != 2:
            continue
        (ax, ay), (bx, by) = pts
        wx0, wx1, wy0, wy1 = min(ax, bx), max(ax, bx), min(ay, by), max(ay, by)
        for ref, (x0, y0, x1, y1), ends in bodies:
            # The segment clipped to the closed box (it is axis-parallel, so the clip is a box too).
            cx0, cx1, cy0, cy1 = max(wx0, x0), min(wx1, x1), max(wy0, y0), min(wy1, y1)
            if cx0 > cx1 or cy0 > cy1:
                continue
            if (cx0, cy0) == (cx1, cy1) and (cx0, cy0) in ends and (cx0, cy0) in pts:
                continue
            fail.append(f"{where}: the wire ({ax / 1e4}, {ay / 1e4})-({bx / 1e4}, {by / 1e4}) runs along or through "
                        f"{ref}'s body (x {x0 / 1e4} to {x1 / 1e4}, y {y0 / 1e4} to {y1 / 1e4} mm) from "
                        f"({cx0 / 1e4}, {cy0 / 1e4}) to ({cx1 / 1e4}, {cy1 / 1e4})")


# KiCad 6's stroke font, from the table scripts/kicad-font-metrics reads out of Debian's KiCad
# (src/text_metrics_newstroke.inc): code point -> (advance, ink x min, x max, y min, y max) in 1/21
# of the size, y down with the baseline near -1.
def stroke_font(path="src/text_metrics_newstroke.inc"):
    text = open(path, encoding="utf-8").read()
    widest = int(re.search(r"newstroke_widest_advance = (\d+);", text).group(1))
    rows = {int(m.group(1), 16): tuple(int(v) for v in m.group(2).split(","))
            for m in re.finditer(r"\{0x([0-9A-F]+), ([-0-9, ]+)\}", text)}
    return rows, widest


STROKE, STROKE_WIDEST = None, None
PEN = 0.1524            # mm: eeschema's default line width (6 mil), the pen of a text of thickness 0
INTERLINE = 1.61        # STROKE_FONT::INTERLINE_PITCH_RATIO: a line's pitch in text sizes
WIRE_HALF = 0.1524 / 2  # a wire's and a symbol's line: half the default width
PLOT_TOLERANCE = 0.02   # mm: KiCad's plot rounds its points to 1e-4 inch, its offsets to 1e-4 mm
# A sheet text and a local label are drawn off their point, up by the text offset (KiCad 6's
# SCH_TEXT::GetSchematicTextOffset: the size times the offset ratio, 0.15 by default, plus the
# pen). A global label's text sits inside its outline, which reaches LABEL_BOX of the size plus the
# pen beyond the text (SCH_GLOBALLABEL's box expansion, 0.375 by default).
TEXT_OFFSET, LABEL_BOX = 0.15, 0.375


def text_lines(text):
    """Per line, the glyphs KiCad draws and their scale (its markup: "~" toggles the overbar and
    the next character is drawn, "^{" and "_{" open an 80 % script that "}" closes)."""
    out = []
    for line in text.split("\n"):
        glyphs, scale, script, i = [], 1.0, False, 0
        while i < len(line):
            c = line[i]
            if c == "~":
                i += 1
                if i == len(line):
                    break
            elif c in "^_" and line[i + 1:i + 2] == "{":
                scale, script, i = 0.8, True, i + 2
                continue
            elif c == "}" and script:
                scale, script, i = 1.0, False, i + 1
                continue
            glyphs.append((line[i], scale))
            i += 1
        out.append(glyphs)
    return out


def stroke_lines(text, size, x, y, hjust, vjust):
    """The box (x0, y0, x1, y1), mm, sheet y down, of a text as KiCad 6's STROKE_FONT::Draw puts it:
    the first baseline at y + size (top), y + size/2 (center) or y (bottom), moved up by the other
    lines' pitch (all of it for bottom, half for center); each line justified alone; across, the
    line's advances plus the pen (ComputeStringBoundaryLimits); up and down, its glyphs' ink plus
    half the pen. A list of (line, box) for the lines with ink."""
    lines = text_lines(text)
    pitch = INTERLINE * size
    base = {"top": y + size, "center": y + size / 2, "bottom": y}[vjust] - \
        (len(lines) - 1) * pitch * {"top": 0, "center": 0.5, "bottom": 1}[vjust]
    out = []
    for k, glyphs in enumerate(lines):
        rows = [(STROKE.get(ord(c), (STROKE_WIDEST, 0, STROKE_WIDEST, -22, 6)), sc) for c, sc in glyphs]
        width = sum(r[0] * sc for r, sc in rows) / 21 * size + PEN
        x0 = {"left": x, "center": x - width / 2, "right": x - width}[hjust]
        inked = [(r, sc) for r, sc in rows if r[1] != r[2] or r[3] != r[4]]
        if not inked:
            continue
        yb = base + k * pitch
        y0 = yb + min(r[3] * sc for r, sc in inked) / 21 * size - PEN / 2
        y1 = yb + max(r[4] * sc for r, sc in inked) / 21 * size + PEN / 2
        out.append(("".join(c for c, _ in glyphs), (x0, y0, x0 + width, y1)))
    return out


def union(boxes):
    boxes = [b for b in boxes if b is not None]
    if not boxes:
        return None
    return (min(b[0] for b in boxes), min(b[1] for b in boxes), max(b[2] for b in boxes), max(b[3] for b in boxes))


def kicad_svg_texts(path):
    """The texts of KiCad's own SVG plot of the sheet (tests/kicad_load.sh --plot): eeschema draws
    each line of a text as a group <g class="stroked-text"><desc>LINE</desc> of stroke paths; per
    line, its string and its ink's box in mm (the paths' points, grown by half the stroke width
    of the group it is drawn in). The plot's unit is the viewBox's: its width over the page's."""
    import html
    svg = open(path, encoding="utf-8").read()
    m = re.search(r'width="([\d.]+)cm" height="[\d.]+cm" viewBox="0 0 ([\d.]+) [\d.]+"', svg)
    if not m:
        raise ParseError(f"{path}: no width in cm and viewBox, as eeschema's SVG plotter writes")
    unit = float(m.group(1)) * 10 / float(m.group(2))
    widths = [(w.start(), float(w.group(1))) for w in re.finditer(r"stroke-width:([\d.]+)", svg)]
    out = []
    for g in re.finditer(r'<g class="stroked-text"><desc>(.*?)</desc>(.*?)</g>', svg, re.S):
        pts = [(float(a), float(b)) for a, b in re.findall(r"[ML]\s*([-\d.]+)[ ,]\s*([-\d.]+)", g.group(2))]
        if not pts:
            continue
        half = max((w for at, w in widths if at < g.start()), default=0.0) / 2
        xs, ys = [q[0] for q in pts], [q[1] for q in pts]
        out.append((html.unescape(g.group(1)),
                    ((min(xs) - half) * unit, (min(ys) - half) * unit, (max(xs) + half) * unit, (max(ys) + half) * unit)))
    return out


def justify_of(node):
    """(horizontal, vertical) justification of an item's (effects ...), and whether it is hidden."""
    eff = one(node, "effects")
    j = heads(eff, "justify")
    words = j[0][1:] if j else []
    h = "left" if "left" in words else "right" if "right" in words else "center"
    v = "top" if "top" in words else "bottom" if "bottom" in words else "center"
    size = float(one(one(eff, "font"), "size")[2])
    return h, v, size, "hide" in eff


def overlaps(a, b):
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def check_text_clear(root, where, libs, find, net_name, fail, plotted=None):
    """7. Every shown text's box (stroke_lines) against every other text, every symbol's body (its
    graphics' bounding box) and pins, its own symbol's too, and every wire but a label's own net's. A symbol field's justification turns with its symbol (KiCad 6's
    SCH_FIELD::GetBoundingBox applies the symbol's transform about its origin: at 180 degrees a
    left-justified field runs to the left of its point).

    With `plotted` (kicad_svg_texts of KiCad's own plot of this file), each text's box is the one
    KiCad drew: every line is found in the plot (the same string, the nearest), its ink must lie
    within the box the stroke font's metrics give (PLOT_TOLERANCE), and the plotted boxes are the
    ones checked."""
    global STROKE, STROKE_WIDEST
    if STROKE is None:
        STROKE, STROKE_WIDEST = stroke_font()
    pool = {}
    for line, box in plotted or []:
        pool.setdefault(line, []).append(box)
    worst = [0.0, ""]

    def boxed(text, size, x, y, h, v, what, exact=True):
        lines = stroke_lines(text, size, x, y, h, v)
        if plotted is None:
            return union(b for _, b in lines)
        drawn = []
        for line, b in lines:
            found = pool.get(line, [])
            if not found:
                fail.append(f"{where}: {what}: KiCad's plot has no line {line!r} left")
                continue
            cx, cy = (b[0] + b[2]) / 2, (b[1] + b[3]) / 2
            q = min(found, key=lambda f: abs((f[0] + f[2]) / 2 - cx) + abs((f[1] + f[3]) / 2 - cy))
            found.remove(q)
            excess = max(b[0] - q[0], q[2] - b[2], b[1] - q[1], q[3] - b[3])
            if exact and excess > worst[0]:
                worst[:] = [excess, f"{what}, line {line!r}"]
            if exact and excess > PLOT_TOLERANCE:
                fail.append(f"{where}: {what}: KiCad drew {line!r} at x {q[0]:.3f} to {q[2]:.3f}, y {q[1]:.3f} to "
                            f"{q[3]:.3f} mm, outside the metrics' box x {b[0]:.3f} to {b[2]:.3f}, y {b[1]:.3f} to {b[3]:.3f} mm")
            drawn.append(q)
        return union(drawn)

    texts = []      # (box, owner, what)
    shapes = []     # (box, owner, what)

    def grow(b, d):
        return (b[0] - d, b[1] - d, b[2] + d, b[3] + d)

    for s in heads(root, "symbol"):
        ang = int(one(s, "at")[3]) if len(one(s, "at")) > 3 else 0
        props = {p[1]: p for p in heads(s, "property")}
        ref = props["Reference"][2] if "Reference" in props else "?"
        box, pins = symbol_geometry(s, libs[one(s, "lib_id")[1]], float)
        for number, (ax, ay), (bx, by) in pins:
            shapes.append((grow((min(ax, bx), min(ay, by), max(ax, bx), max(ay, by)), WIRE_HALF), ("symbol", ref),
                           f"{ref}'s pin {number}"))
        if box:
            shapes.append((grow(box, WIRE_HALF), ("symbol", ref), f"{ref}'s body"))
        for name, p in props.items():
            h, v, size, hidden = justify_of(p)
            if hidden or not p[2]:
                continue
            if ang == 180:
                h = {"left": "right", "right": "left"}.get(h, h)
                v = {"top": "bottom", "bottom": "top"}.get(v, v)
            elif ang != 0:
                fail.append(f"{where}: {ref} is turned {ang} degrees; this check boxes fields at 0 and 180 only")
            pa = one(p, "at")
            what = f"{ref}'s {name} {p[2]!r}"
            texts.append((boxed(p[2], size, float(pa[1]), float(pa[2]), h, v, what), ("symbol", ref), what))
    for w in heads(root, "wire"):
        (ax, ay), (bx, by) = [(float(q[1]), float(q[2])) for q in heads(one(w, "pts"), "xy")]
        net = net_name.get(find((fnum(ax), fnum(ay))))
        shapes.append((grow((min(ax, bx), min(ay, by), max(ax, bx), max(ay, by)), WIRE_HALF), ("net", net),
                       f"the wire ({ax}, {ay})-({bx}, {by}) of net {net}"))
    for kind in ("text", "label", "global_label"):
        for t in heads(root, kind):
            h, v, size, hidden = justify_of(t)
            at = one(t, "at")
            owner = ("net", t[1]) if kind != "text" else ("text", t[1])
            first = t[1].split("\n")[0] + (" ..." if "\n" in t[1] else "")
            what = f"the {kind} {first!r}"
            x, y = float(at[1]), float(at[2])
            if kind != "global_label":
                box = boxed(t[1], size, x, y - (TEXT_OFFSET * size + PEN), h, v, what)
            else:  # the outline's reach round the text, which starts past the outline's point
                margin = LABEL_BOX * size + PEN
                box = boxed(t[1], size, x + margin, y, h, "center", what, exact=False)
                box = grow(box, margin) if box else None
            texts.append((box, owner, what))
    if plotted is not None:
        print(f"{where}: KiCad's plotted text lies within the metrics' boxes to {worst[0]:.4f} mm (worst: {worst[1]})")
    for i, (box, owner, what) in enumerate(texts):
        if box is None:
            continue
        for other, o_owner, o_what in texts[i + 1:]:
            if other is not None and overlaps(box, other):
                fail.append(f"{where}: {what} overlaps {o_what}")
        for shape, s_owner, s_what in shapes:
            if (s_owner[0] == "symbol" or s_owner != owner) and overlaps(box, shape):
                fail.append(f"{where}: {what} at x {box[0]:.2f} to {box[2]:.2f} mm, y {box[1]:.2f} to {box[3]:.2f} "
                            f"mm overlaps {s_what}")


SI = {"f": 1e-15, "p": 1e-12, "n": 1e-9, "u": 1e-6, "m": 1e-3, "k": 1e3, "meg": 1e6, "g": 1e9, "t": 1e12}


def spice_number(text):
    m = re.fullmatch(r"([-+0-9.eE]+?)(meg|[fpnumkgt])?", text.lower())
    return float(m.group(1)) * SI.get(m.group(2) or "", 1.0)


def check_directive(exe, design, where, root, fail):
    directives = [t[1] for t in heads(root, "text") if t[1].startswith(".")]
    if len(directives) != 1:
        fail.append(f"{where}: {len(directives)} sheet texts start with \".\" (SPICE directives), not one: {directives}")
        return
    words = directives[0].split()
    if len(words) != 5 or words[:2] != [".ac", "dec"]:
        fail.append(f"{where}: the directive {directives[0]!r} is not \".ac dec N F1 F2\"")
        return
    n, f1, f2 = int(words[2]), spice_number(words[3]), spice_number(words[4])
    # ngspice's decade sweep: N points a decade from F1, up to F2.
    sweep = [f1 * 10 ** (k / n) for k in range(int(round(n * math.log10(f2 / f1))) + 1)]
    resp = json.loads(subprocess.run([exe, "response", design, "--json"], check=True, capture_output=True,
                                     text=True).stdout)["points"]
    if len(sweep) != len(resp) or any(abs(a - p["frequency_hz"]) > 1e-9 * a for a, p in zip(sweep, resp)):
        fail.append(f"{where}: {directives[0]!r} sweeps {len(sweep)} frequencies {sweep[0]:g} to {sweep[-1]:g} Hz, "
                    f"response's default {len(resp)} from {resp[0]['frequency_hz']:g} to {resp[-1]['frequency_hz']:g} Hz")


def check_kicad_netlist(xml_path, where, placed, pin_net, fail):
    """5. KiCad's own reading (tests/kicad_load.sh --netlist): the intermediate netlist eeschema
    writes for its BOM generators (XML, export version "E") has the symbols of this file, each
    with its reference as the file gives it (none renumbered), and puts every pin on the net this
    check's own reading gives it: a local label's net as "/name", the global gnd as "gnd", a pin
    on no wire as an "unconnected-(...)" net of its own."""
    import xml.etree.ElementTree as ET
    root = ET.parse(xml_path).getroot()
    if root.tag != "export" or root.get("version") != "E":
        fail.append(f"{where}: {xml_path} is not eeschema's netlist export (version E)")
        return
    comps = {c.get("ref") for c in root.iter("comp")}
    if comps != set(placed):
        fail.append(f"{where}: KiCad's netlist has the symbols {sorted(comps)}, the file {sorted(placed)}")
    kicad = {}
    for net in root.iter("net"):
        name = net.get("name", "")
        for node in net.iter("node"):
            kicad[(node.get("ref"), node.get("pin"))] = name
    for (ref, pin), ours in pin_net.items():
        theirs = kicad.get((ref, pin))
        if theirs is None:
            fail.append(f"{where}: KiCad's netlist has no pin {ref}.{pin}")
        elif ours is None:
            if not theirs.startswith("unconnected-"):
                fail.append(f"{where}: {ref}.{pin} is on no net here, on {theirs} in KiCad's netlist")
        elif theirs.lstrip("/") != ours:
            fail.append(f"{where}: {ref}.{pin} is on {ours} here, on {theirs} in KiCad's netlist")
    extra = set(kicad) - set(pin_net)
    if extra:
        fail.append(f"{where}: KiCad's netlist has pins this reading does not: {sorted(extra)}")


def kicad_spice_netlist(placed, pin_net, global_names):
    """The netlist KiCad 6's simulator writes from the Spice fields (eeschema
    netlist_exporter_pspice.cpp, Format/ProcessNetlist/GetSpiceDevice): per enabled symbol, the
    primitive letter before the reference unless the reference starts with it, the nets of the
    pins Spice_Node_Sequence lists in its order, then Spice_Model; an .include per
    Spice_Lib_File. A local label's net is "/name", a global label's "name" (ngspice reads "gnd"
    as node 0)."""
    libs, lines = [], []
    for ref, (lib_id, props, lp) in placed.items():
        if props.get("Spice_Netlist_Enabled", "Y").upper() in ("N", "0", "F", "FALSE"):
            raise ValueError(f"{ref} is left out of the simulation (Spice_Netlist_Enabled N)")
        prim = props.get("Spice_Primitive", ref[0])
        seq = props.get("Spice_Node_Sequence", " ".join(p[0] for p in lp)).split()
        nets = []
        for num in seq:
            n = pin_net.get((ref, num))
            if n is None:
                raise ValueError(f"{ref} pin {num} of Spice_Node_Sequence is on no net")
            nets.append(n if n in global_names else "/" + n)
        device = ref if ref[0] == prim else prim + ref
        lines.append(" ".join([device] + nets + [props.get("Spice_Model", props.get("Value", ""))]))
        if props.get("Spice_Lib_File") and props["Spice_Lib_File"] not in libs:
            libs.append(props["Spice_Lib_File"])
    return libs, lines


def ngspice_ac(deck_lines, node, tmp):
    """v(node) of an .ac dec 10 0.1 1000 run: a list of complex values."""
    import os
    data = os.path.join(tmp, "ac.txt")
    deck = "\n".join(deck_lines + [".control", "ac dec 10 0.1 1000", f"wrdata {data} v({node})", "quit", ".endc", ".end", ""])
    path = os.path.join(tmp, "deck.cir")
    open(path, "w").write(deck)
    subprocess.run(["ngspice", "-b", path], check=True, capture_output=True, text=True, cwd=tmp)
    out = []
    for ln in open(data):
        t = ln.split()
        if len(t) >= 3:
            out.append(complex(float(t[1]), float(t[2])))
    return out


def check_spice(exe, design, where, placed, pin_net, global_names, spice_lib, fail):
    """4. The sheet simulates: the netlist its Spice fields imply, with the spice-subckt library,
    gives in ngspice the `spice` deck's response at the output, within 1e-5 of its largest."""
    import os, tempfile
    try:
        libs, lines = kicad_spice_netlist(placed, pin_net, global_names)
    except ValueError as e:
        fail.append(f"{where}: the sheet does not simulate: {e}")
        return
    with tempfile.TemporaryDirectory() as tmp:
        for lib in libs:
            if os.path.basename(lib) != lib:
                fail.append(f"{where}: Spice_Lib_File {lib} is not a file name beside the sheet")
                return
            subprocess.run([exe, "export", design, "--format", "spice-subckt", "--out", os.path.join(tmp, lib)], check=True)
        deck = subprocess.run([exe, "spice", design], check=True, capture_output=True, text=True).stdout
        out = re.search(r"output node (\S+)", deck).group(1)
        ref_lines = [ln for ln in deck.splitlines() if not ln.startswith(".")]
        want = ngspice_ac(ref_lines, f"{out},gnd_0v", tmp)
        node = out if out in global_names else "/" + out
        got = ngspice_ac([".title KiCad schematic"] + [f'.include "{lib}"' for lib in libs] + lines, node, tmp)
    if len(got) != len(want) or not want:
        fail.append(f"{where}: the sheet's ac run has {len(got)} points, the deck's {len(want)}")
        return
    scale = max(abs(w) for w in want)
    worst = max(abs(g - w) for g, w in zip(got, want)) / scale
    if not worst < 1e-5:
        fail.append(f"{where}: the sheet's response differs from the spice deck's by {worst:.3g} of its largest")


def main():
    exe, args = sys.argv[1], sys.argv[2:]
    opts = {"--kicad-xml": None, "--kicad-svg": None, "--sheet": None}
    while args[:1] and args[0] in opts:
        opts[args[0]], args = args[1], args[2:]
    fail = []
    import tempfile, os
    plotted = kicad_svg_texts(opts["--kicad-svg"]) if opts["--kicad-svg"] else None
    with tempfile.TemporaryDirectory() as tmp:
        for design in args or sorted(glob.glob("designs/*.json")):
            out = opts["--sheet"] or os.path.join(tmp, os.path.basename(design) + ".kicad_sch")
            if not opts["--sheet"]:
                subprocess.run([exe, "export", design, "--format", "kicad-sch", "--out", out], check=True)
            check(exe, out, design, fail, kicad_xml=opts["--kicad-xml"], plotted=plotted)
    for f in fail:
        print(f)
    sys.exit(1 if fail else 0)


main()
