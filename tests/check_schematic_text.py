#!/usr/bin/env python3
"""No two texts of the schematic SVG overlap (issue 27: the part name touched the CMID label), on
every shipped design.

Each <text> gets a box estimated from its font size and its string, with the metrics read from
the font file that renders it: the SVG asks for font-family "sans-serif", and the file is the one
fontconfig gives for it (`fc-match -f '%{file}' sans-serif`, or "sans-serif:bold" for a bold
text; Chromium takes its fonts from fontconfig too). On Debian that is fonts-dejavu-core's
DejaVuSans.ttf and DejaVuSans-Bold.ttf. From the file: the characters' advance widths (its
`cmap` and `hmtx` tables), the pair kerning of its `kern` table, and the ascender and descender
of its `hhea` table. The width is the sum of the advances and kerns, placed by the text-anchor;
the height runs from the ascender above the baseline to the descender below. Two boxes that
share any area fail.

The layout reserves the same boxes (src/text_extent.hpp measures them from the same font data,
src/text_metrics_dejavu.inc, which scripts/font-metrics writes with this file's reader), 1 px
apart; this check is the independent reading of the SVG it wrote.

How close the boxes are to Chromium's own layout is measured with --chromium: headless Chromium
lays out each SVG and gives every text's getBBox() and its ink (a canvas's measureText() in the
text's font: actualBoundingBoxLeft/Right/Ascent/Descent at its anchor and baseline); the largest
differences from getBBox(), in px, and the largest reach of the ink out of the box here are
printed (docs/file-formats.md, "schematic-svg", gives the figures), and one over TOLERANCE_PX
fails. So does any two of Chromium's own boxes (getBBox() joined with the ink) sharing area.

usage: check_schematic_text.py GYROCHAIN [SVG ...]   (run from the project directory; with SVG
       files, those are checked instead of the shipped designs' schematics)
       check_schematic_text.py --chromium GYROCHAIN [SVG ...]
"""
import glob
import html
import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

SVG = "{http://www.w3.org/2000/svg}"
TOLERANCE_PX = 0.05  # for --chromium: 0.014 px measured on the shipped designs
DEBIAN_FILES = {False: "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                True: "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf"}


class Font:
    """The metrics of a TrueType file that the boxes need, read with struct (the OpenType spec's
    `head`, `hhea`, `hmtx`, `cmap` formats 4 and 12, and `kern` format 0)."""

    def __init__(self, path):
        self.path = path
        with open(path, "rb") as f:
            data = f.read()
        tables = {}
        for i in range(struct.unpack(">H", data[4:6])[0]):
            tag, _, offset, length = struct.unpack(">4sIII", data[12 + 16 * i:28 + 16 * i])
            tables[tag.decode("latin-1")] = (offset, length)
        for need in ("head", "hhea", "hmtx", "cmap"):
            if need not in tables:
                raise ValueError(f"{path}: no {need} table (not a TrueType font file)")

        def at(tag):
            return tables[tag][0]

        self.units_per_em = struct.unpack(">H", data[at("head") + 18:at("head") + 20])[0]
        hhea = at("hhea")
        self.ascender, self.descender = struct.unpack(">hh", data[hhea + 4:hhea + 8])
        count = struct.unpack(">H", data[hhea + 34:hhea + 36])[0]
        hmtx = at("hmtx")
        self.advances = [struct.unpack(">H", data[hmtx + 4 * g:hmtx + 4 * g + 2])[0] for g in range(count)]
        self.glyph_of = self._cmap(data, at("cmap"))
        self.kerns = self._kern(data, at("kern")) if "kern" in tables else {}
        # Each glyph's outline box (xMin, xMax), from `loca` and `glyf` (0, 0 for an empty glyph).
        self.ink = {}
        if "loca" in tables and "glyf" in tables:
            long_offsets = struct.unpack(">h", data[at("head") + 50:at("head") + 52])[0] == 1
            loca, glyf = at("loca"), at("glyf")
            n = len(self.advances) if "maxp" not in tables else struct.unpack(">H", data[at("maxp") + 4:at("maxp") + 6])[0]
            if long_offsets:
                offs = struct.unpack(f">{n + 1}I", data[loca:loca + 4 * (n + 1)])
            else:
                offs = [2 * o for o in struct.unpack(f">{n + 1}H", data[loca:loca + 2 * (n + 1)])]
            for g in range(n):
                if offs[g + 1] > offs[g]:
                    xmin, _, xmax = struct.unpack(">hhh", data[glyf + offs[g] + 2:glyf + offs[g] + 8])
                    self.ink[g] = (xmin, xmax)

    @staticmethod
    def _cmap(data, base):
        subtables = {}
        for i in range(struct.unpack(">H", data[base + 2:base + 4])[0]):
            platform, encoding, offset = struct.unpack(">HHI", data[base + 4 + 8 * i:base + 12 + 8 * i])
            subtables[(platform, encoding)] = base + offset
        glyphs = {}
        for key in ((3, 10), (0, 4), (3, 1), (0, 3)):
            if key not in subtables:
                continue
            s = subtables[key]
            fmt = struct.unpack(">H", data[s:s + 2])[0]
            if fmt == 12:
                for j in range(struct.unpack(">I", data[s + 12:s + 16])[0]):
                    first, last, glyph = struct.unpack(">III", data[s + 16 + 12 * j:s + 28 + 12 * j])
                    for c in range(first, last + 1):
                        glyphs[c] = glyph + c - first
                return glyphs
            if fmt == 4:
                segs = struct.unpack(">H", data[s + 6:s + 8])[0] // 2
                ends = struct.unpack(f">{segs}H", data[s + 14:s + 14 + 2 * segs])
                starts_at = s + 16 + 2 * segs
                starts = struct.unpack(f">{segs}H", data[starts_at:starts_at + 2 * segs])
                deltas = struct.unpack(f">{segs}h", data[starts_at + 2 * segs:starts_at + 4 * segs])
                range_at = starts_at + 4 * segs
                offsets = struct.unpack(f">{segs}H", data[range_at:range_at + 2 * segs])
                for k in range(segs):
                    for c in range(starts[k], ends[k] + 1):
                        if c == 0xFFFF:
                            continue
                        if offsets[k] == 0:
                            g = (c + deltas[k]) & 0xFFFF
                        else:
                            p = range_at + 2 * k + offsets[k] + 2 * (c - starts[k])
                            g = struct.unpack(">H", data[p:p + 2])[0]
                            g = (g + deltas[k]) & 0xFFFF if g else 0
                        glyphs[c] = g
                return glyphs
        raise ValueError("no Unicode cmap subtable of format 4 or 12")

    @staticmethod
    def _kern(data, base):
        pairs = {}
        p = base + 4
        for _ in range(struct.unpack(">H", data[base + 2:base + 4])[0]):
            _, length, coverage = struct.unpack(">HHH", data[p:p + 6])
            if coverage >> 8 == 0 and coverage & 1:  # format 0, horizontal
                for j in range(struct.unpack(">H", data[p + 6:p + 8])[0]):
                    left, right, value = struct.unpack(">HHh", data[p + 14 + 6 * j:p + 20 + 6 * j])
                    pairs[(left, right)] = value
            p += length
        return pairs

    def advance(self, g):
        return self.advances[min(g, len(self.advances) - 1)]

    def extent(self, text, size):
        """(advance, left, right) of the string at this size in px, from its start: the advance
        with the kerning, and the box Chromium gives it, the advance box joined with each glyph's
        outline box rounded out to whole px (Skia's glyph bounds)."""
        glyphs = [self.glyph_of.get(ord(c), 0) for c in text]
        scale = size / self.units_per_em
        pen, left, right = 0.0, 0.0, 0.0
        for i, g in enumerate(glyphs):
            if i:
                pen += self.kerns.get((glyphs[i - 1], g), 0) * scale
            xmin, xmax = self.ink.get(g, (0, 0))
            if xmax > xmin:
                left, right = min(left, pen + math.floor(xmin * scale)), max(right, pen + math.ceil(xmax * scale))
            pen += self.advance(g) * scale
        return pen, left, max(right, pen)

    def line(self, size):
        """(above, below) the baseline in px: the ascender and descender, rounded to whole px as
        Chromium's font data rounds them."""
        scale = size / self.units_per_em
        return round(self.ascender * scale), round(-self.descender * scale)


_fonts = {}


def font(bold):
    """The file fontconfig renders the SVG's sans-serif with (Debian's DejaVu file without fc-match)."""
    if bold not in _fonts:
        path = None
        if shutil.which("fc-match"):
            path = subprocess.run(["fc-match", "-f", "%{file}", "sans-serif:bold" if bold else "sans-serif"],
                                  capture_output=True, text=True).stdout.strip() or None
        path = path or DEBIAN_FILES[bold]
        if not os.path.exists(path):
            sys.exit(f"check_schematic_text: error: no font file for sans-serif ({path}): "
                     "install fonts-dejavu-core (scripts/bootstrap)")
        _fonts[bold] = Font(path)
    return _fonts[bold]


def boxes(svg_text):
    """(x0, y0, x1, y1, text) of every <text>, the attributes inherited from enclosing groups."""
    out = []

    def walk(el, inherited):
        attrs = dict(inherited)
        for k in ("font-size", "font-weight", "text-anchor"):
            if el.get(k) is not None:
                attrs[k] = el.get(k)
        if el.tag == SVG + "text":
            s = "".join(el.itertext())
            size = float(attrs.get("font-size", "16"))
            f = font(attrs.get("font-weight") == "bold")
            w, left, right = f.extent(s, size)
            x, y = float(el.get("x")), float(el.get("y"))
            anchor = attrs.get("text-anchor", "start")
            x0 = x - w if anchor == "end" else x - w / 2 if anchor == "middle" else x  # the pen's start
            above, below = f.line(size)
            out.append((x0 + left, y - above, x0 + right, y + below, s))
        for child in el:
            walk(child, attrs)

    walk(ET.fromstring(svg_text.encode()), {})
    return out


def overlaps(svg_text, b=None):
    """The pairs of texts whose boxes share area (the boxes estimated here, or those given)."""
    b = boxes(svg_text) if b is None else b
    found = []
    for i in range(len(b)):
        for j in range(i + 1, len(b)):
            p, q = b[i], b[j]
            if min(p[2], q[2]) > max(p[0], q[0]) and min(p[3], q[3]) > max(p[1], q[1]):
                found.append(f"{p[4]!r} at ({p[0]:.1f}..{p[2]:.1f}, {p[1]:.1f}..{p[3]:.1f}) and "
                             f"{q[4]!r} at ({q[0]:.1f}..{q[2]:.1f}, {q[1]:.1f}..{q[3]:.1f})")
    return found


def chromium_boxes(svg_texts):
    """Chromium's box of every <text> of each SVG, in document order, as [getBBox(), ink]: the
    SVGs inline in one page whose script writes the boxes into the DOM, read back with --dump-dom.
    The ink is what Chromium draws, from a canvas's measureText() in the text's font, its
    actualBoundingBox{Left,Right,Ascent,Descent} placed at the text's anchor and baseline (the
    getBBox() of a text holds its advance and its glyphs' bounds rounded out; the ink is the
    outlines themselves)."""
    page = "<!DOCTYPE html><html><body>" + "".join(
        f"<div>{re.sub(r'^<[?]xml[^>]*>', '', t.strip())}</div>" for t in svg_texts) + """
<pre id="out"></pre><script>
document.fonts.ready.then(() => {
  const ctx = document.createElement("canvas").getContext("2d");
  const all = [...document.querySelectorAll("body > div > svg")].map(svg =>
    [...svg.querySelectorAll("text")].map(t => {
      const b = t.getBBox(), style = getComputedStyle(t);
      ctx.font = `${style.fontWeight} ${style.fontSize} ${style.fontFamily}`;
      ctx.textAlign = {start: "left", middle: "center", end: "right"}[style.textAnchor] || "left";
      ctx.textBaseline = "alphabetic";
      const m = ctx.measureText(t.textContent), x = t.x.baseVal[0].value, y = t.y.baseVal[0].value;
      return [[b.x, b.y, b.x + b.width, b.y + b.height],
              [x - m.actualBoundingBoxLeft, y - m.actualBoundingBoxAscent, x + m.actualBoundingBoxRight, y + m.actualBoundingBoxDescent]];
    }));
  document.getElementById("out").textContent = "BOXES" + JSON.stringify(all) + "BOXES";
});
</script></body></html>"""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "texts.html")
        with open(path, "w", encoding="utf-8") as f:
            f.write(page)
        run = subprocess.run(["chromium", "--headless=new", "--no-sandbox", "--disable-gpu",
                              "--virtual-time-budget=10000", "--dump-dom", "file://" + path],
                             capture_output=True, text=True, timeout=120)
    m = re.search(r"BOXES(.*?)BOXES", html.unescape(run.stdout), re.S)
    if not m:
        sys.exit(f"check_schematic_text: error: chromium printed no boxes: {run.stderr[-600:]}")
    return json.loads(m.group(1))


def main(argv):
    compare = argv[:1] == ["--chromium"]
    if compare:
        argv = argv[1:]
    exe = argv[0]
    if len(argv) > 1:
        inputs = [(f, open(f, encoding="utf-8").read()) for f in argv[1:]]
    else:
        inputs = [(d, subprocess.run([exe, "export", d, "--format", "schematic-svg", "--out", "-"], check=True,
                                     capture_output=True, text=True).stdout) for d in sorted(glob.glob("designs/*.json"))]
    if compare:
        if not shutil.which("chromium"):
            print("skipped: chromium is not installed (scripts/bootstrap)")
            return 77
        worst = {"left": (0.0, ""), "right": (0.0, ""), "width": (0.0, ""), "top": (0.0, ""), "bottom": (0.0, "")}
        # How far Chromium's ink reaches out of the box estimated here, each side (positive: out).
        ink_out = {"left": (0.0, ""), "right": (0.0, ""), "top": (0.0, ""), "bottom": (0.0, "")}
        count, fail = 0, []
        for (name, text), theirs in zip(inputs, chromium_boxes([t for _, t in inputs])):
            ours = boxes(text)
            if len(ours) != len(theirs):
                print(f"{name}: {len(ours)} texts here, {len(theirs)} in Chromium")
                return 1
            reserved = []  # Chromium's getBBox() joined with its ink: the box a text takes
            for (x0, y0, x1, y1, s), ((cx0, cy0, cx1, cy1), (ix0, iy0, ix1, iy1)) in zip(ours, theirs):
                count += 1
                for key, d in (("left", x0 - cx0), ("right", x1 - cx1), ("width", (x1 - x0) - (cx1 - cx0)),
                               ("top", y0 - cy0), ("bottom", y1 - cy1)):
                    if abs(d) > abs(worst[key][0]):
                        worst[key] = (d, f"{name}: {s!r}")
                if ix1 > ix0:  # a text with ink (not all spaces)
                    for key, d in (("left", x0 - ix0), ("right", ix1 - x1), ("top", y0 - iy0), ("bottom", iy1 - y1)):
                        if d > ink_out[key][0]:
                            ink_out[key] = (d, f"{name}: {s!r}")
                    cx0, cy0, cx1, cy1 = min(cx0, ix0), min(cy0, iy0), max(cx1, ix1), max(cy1, iy1)
                reserved.append((cx0, cy0, cx1, cy1, s))
            fail += [f"{name}: texts overlap in Chromium: {o}" for o in overlaps(text, reserved)]
        print(f"{len(inputs)} schematics, {count} texts; estimate minus Chromium's getBBox(), the largest in px:")
        for key, (d, where) in worst.items():
            print(f"  {key:6} {d:+.3f}  ({where})")
        print("Chromium's ink (canvas measureText) past the estimate, the largest in px (0: inside):")
        for key, (d, where) in ink_out.items():
            print(f"  {key:6} {d:+.3f}  ({where})")
        off = [key for key, (d, _) in worst.items() if abs(d) > TOLERANCE_PX]
        off += [f"ink {key}" for key, (d, _) in ink_out.items() if d > TOLERANCE_PX]
        if off:
            print(f"the estimate is off Chromium's layout by more than {TOLERANCE_PX} px ({', '.join(off)})")
        for f in fail:
            print(f)
        print(f"{len(fail)} overlaps of Chromium's boxes (getBBox() joined with the ink)")
        return 1 if off or fail else 0
    fail = []
    count = 0
    for name, text in inputs:
        count += len(boxes(text))
        fail += [f"{name}: texts overlap: {o}" for o in overlaps(text)]
    for f in fail:
        print(f)
    print(f"{len(inputs)} schematics, {count} texts, {len(fail)} overlaps "
          f"(metrics of {font(False).path} and {font(True).path})")
    return 1 if fail else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
