#!/usr/bin/env python3
"""bom-csv names the series that was asked for (issue 27), on designs from `design` and on the
shipped designs.

1. A design from `design` (every shipped requirements file that designs) records its requirements'
   series in the written file ("series", docs/file-formats.md), and `export --format bom-csv`
   without --set series.* gives each part the series `design`'s own BOM gives it: the asked series where
   the value is in it, and where it is not, a Series cell that says so.
2. Every shipped design: without a "series", no cell says "asked" (each part's tolerance's series);
   with one added to the file, each resistor and capacitor chosen for the chain names it (or says
   its value is not in it), while the gyro's own support parts keep their own: their sheet's
   tolerance's series, or none where the sheet gives no tolerance (both listings say so).

usage: check_bom_series.py GYROCHAIN   (run from the project directory)
"""
import csv
import glob
import io
import json
import os
import subprocess
import sys
import tempfile

from support_parts import support_refs

exe = sys.argv[1]
fail = []


def bom_csv(path):
    out = subprocess.run([exe, "export", path, "--format", "bom-csv", "--out", "-"], check=True,
                         capture_output=True, text=True).stdout
    rows = {}
    for row in csv.DictReader(io.StringIO(out, newline="")):
        for ref in row["Designator"].split(","):
            rows[ref] = row
    return rows


def text_bom(stdout):
    """ref -> (kind, series) from design's text BOM."""
    lines = stdout.splitlines()
    start = lines.index("bill of materials") + 1
    header = lines[start]
    at, role = header.index("series"), header.index("role")
    out = {}
    for line in lines[start + 1:]:
        if not line or line.startswith("warning:"):
            break
        out[line.split()[0]] = (line.split()[1], line[at:role].strip())
    return out


with tempfile.TemporaryDirectory() as tmp:
    designed = 0
    for req in sorted(glob.glob("designs/requirements/*.json")):
        path = os.path.join(tmp, os.path.basename(req))
        run = subprocess.run([exe, "design", req, "--out", path], capture_output=True, text=True)
        if run.returncode != 0:
            continue  # a requirements file no design meets (adxrs150_infeasible)
        designed += 1
        asked = json.load(open(req, encoding="utf-8")).get("series", {})
        asked = {"resistor": asked.get("resistor", "E96"), "capacitor": asked.get("capacitor", "E12")}
        written = json.load(open(path, encoding="utf-8")).get("series")
        if written != asked:
            fail.append(f"{req}: the written design's series is {written}, the requirements ask {asked}")
        text, rows = text_bom(run.stdout), bom_csv(path)
        for ref, (kind, series) in text.items():
            if kind not in ("resistor", "capacitor"):
                continue
            cell = rows[ref]["Series"]
            if " asked; " in cell:
                if not cell.startswith(asked[kind] + " asked; ") or series == asked[kind]:
                    fail.append(f"{req}: {ref}: bom-csv says {cell!r}, design's BOM {series!r}")
            elif rows[ref]["Tolerance"] == "not given":  # a support part whose sheet gives none: no series in either
                if cell != "none: its data sheet gives no tolerance" or series != "-":
                    fail.append(f"{req}: {ref}: no tolerance given, yet bom-csv names series {cell!r}, design's BOM {series!r}")
            elif cell != series:
                fail.append(f"{req}: {ref}: bom-csv names series {cell!r}, design's BOM {series!r}")
    if designed < 4:
        fail.append(f"only {designed} shipped requirements files designed")

    for design in sorted(glob.glob("designs/*.json")):
        spec = json.load(open(design, encoding="utf-8"))
        plain = dict(spec)
        plain.pop("series", None)
        path = os.path.join(tmp, "shipped_" + os.path.basename(design))
        json.dump(plain, open(path, "w", encoding="utf-8"))
        rows = bom_csv(path)
        gyro = rows["U1"]["Value"]
        for ref, row in rows.items():
            if "asked" in row["Series"]:
                fail.append(f"{design}: no series in the file, yet {ref}'s is {row['Series']!r}")
        json.dump(dict(plain, series={"resistor": "E24", "capacitor": "E6"}), open(path, "w", encoding="utf-8"))
        rows2 = bom_csv(path)
        chosen = 0
        for ref, row in rows2.items():
            want = {"resistor": "E24", "capacitor": "E6"}.get(row["Description"])
            if want is None:
                continue
            if ref in support_refs(gyro):
                if row["Series"] != rows[ref]["Series"]:
                    fail.append(f"{design}: support part {ref} moved from {rows[ref]['Series']!r} to {row['Series']!r}")
                continue
            chosen += 1
            if not (row["Series"] == want or row["Series"].startswith(want + " asked; ")):
                fail.append(f"{design}: with series {want} in the file, {ref}'s Series is {row['Series']!r}")
        if chosen == 0:
            fail.append(f"{design}: no resistor or capacitor to check")
for f in fail:
    print(f)
sys.exit(1 if fail else 0)
