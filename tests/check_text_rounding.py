#!/usr/bin/env python3
"""Text output is rounded (issue 13 item 8): the readable output of every command that takes a
design, on every shipped design, and of `design` and `calibrate`, has no number with more than 10
significant digits (solver noise such as 12.499999999998401 had 17). JSON keeps full precision;
`spice` writes a deck, not text for a reader, and is left out.

usage: check_text_rounding.py GYROCHAIN WORKDIR   (run from the project directory)
"""
import glob
import os
import re
import subprocess
import sys

exe, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
runs = [
    ["design", "designs/requirements/adxrs150_300dps_12bit.json"],
    ["calibrate", "tests/data/calibrate_small.csv", "--design", "designs/adxrs150.json"],
    ["allan", "tests/data/allan_static_adxrs150.csv", "--column", "output_v", "--design", "designs/adxrs150.json"],
]
for design in sorted(glob.glob("designs/*.json")):
    runs += [
        ["info", design],
        ["response", design],
        ["step", design],
        ["simulate", design, "--constant", "10", "--duration", "0.2"],
        ["cout", design, "--bandwidth", "30"],
        ["rnull", design, "--range=-50:60"],
        ["range", design, "--full-scale", "250"],
        ["tolerance", design, "--trials", "200"],
    ]
# A significand with more than 10 digits: leading zeros (0.000123) and an exponent do not count.
number = re.compile(r"(?<![\w.])[-+]?(\d+\.\d+|\d+)(?:[eE][-+]?\d+)?(?![\w.])")
bad, checked = [], 0
for args in runs:
    p = subprocess.run([exe] + args, capture_output=True, text=True)
    if p.returncode != 0:
        # A calculator that refuses a design (e.g. a target it cannot reach) has nothing to round.
        if p.returncode == 2 and p.stderr.count("\n") == 1:
            continue
        sys.exit(f"{' '.join(args)} exited {p.returncode}: {p.stderr.strip()}")
    checked += 1
    for line in p.stdout.splitlines():
        for m in number.finditer(line):
            digits = m.group(1).replace(".", "").lstrip("0")
            if len(digits) > 10:
                bad.append(f"{' '.join(args)}: {m.group(0)} in: {line.strip()}")
if bad:
    sys.exit("unrounded numbers in text output:\n" + "\n".join(bad[:20]))
print(f"text rounding ok: {checked} outputs")
