#!/usr/bin/env python3
"""The screenshots scripts/screenshots makes (issue 27) are in docs/images/, each a PNG of a
readable size, and each cited by the doc that shows it. Freshness is not checked: a checkout
gives every file the same time, so remake them with scripts/screenshots after a change.

usage: check_screenshots.py   (run from the project directory)
"""
import struct
import sys

shots = {"docs/images/report-adxrs150_adc.png": "docs/user-guide.md",
         "docs/images/page-schematic-1280.png": "docs/web.md",
         "docs/images/kicad_adxrs150_adc.png": "docs/file-formats.md"}
fail = []
for png, doc in shots.items():
    try:
        head = open(png, "rb").read(24)
    except OSError as e:
        fail.append(f"{png}: {e.strerror} (scripts/screenshots makes it)")
        continue
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        fail.append(f"{png}: not a PNG")
        continue
    w, h = struct.unpack(">II", head[16:24])
    if w < 800 or h < 400:
        fail.append(f"{png}: {w}x{h} px, too small to read")
    if png.split("/", 1)[1] not in open(doc, encoding="utf-8").read():
        fail.append(f"{png}: not shown in {doc}")
for f in fail:
    print(f)
sys.exit(1 if fail else 0)
