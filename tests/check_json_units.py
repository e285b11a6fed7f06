#!/usr/bin/env python3
"""One unit family per quantity (issue 13 item 8): run the --json output of every command on the
shipped designs and fail on any key ending _v_per_dps (every sensitivity and gain a command prints
is in mV/(deg/s), keys ending _mv_per_dps), and on a range object with a bare null_v (its two nulls
are null_untrimmed_v and null_retrimmed_v).

usage: check_json_units.py GYROCHAIN WORKDIR   (run from the project directory)
"""
import json
import os
import subprocess
import sys

exe, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
d150, adc = "designs/adxrs150.json", "designs/adxrs150_adc.json"
log = "tests/data/allan_static_adxrs150.csv"
tlog = "tests/data/calibrate_log_temp.csv"
req = "designs/requirements/adxrs150_300dps_12bit.json"
cal = os.path.join(work, "cal.json")

# (what, arguments); each prints one JSON object on stdout, or writes one (the report).
runs = [
    ("calibrate", ["calibrate", "tests/data/calibrate_small.csv", "--design", d150, "--json", "--out", cal]),
    ("calibrate temperature", ["calibrate", tlog, "--log", "--settle", "1", "--interval", "5",
                               "--temperature-column", "temperature_c", "--json"]),
    ("allan", ["allan", log, "--column", "output_v", "--design", d150, "--json"]),
    ("allan calibration", ["allan", log, "--column", "output_v", "--calibration", cal, "--json"]),
    ("design", ["design", req, "--out", os.path.join(work, "designed.json"), "--json"]),
]
for design in (d150, adc):
    runs += [
        ("info", ["info", design, "--json"]),
        ("response", ["response", design, "--json"]),
        ("step", ["step", design, "--json"]),
        ("simulate", ["simulate", design, "--constant", "10", "--duration", "1", "--json"]),
        ("cout", ["cout", design, "--bandwidth", "40", "--json"]),
        ("rnull", ["rnull", design, "--range", "-50:60", "--json"]),
        ("range", ["range", design, "--rext", "330k", "--json"]),
        ("range calibration", ["range", design, "--rext", "330k", "--calibration", cal, "--json"]),
        ("tolerance", ["tolerance", design, "--trials", "200", "--json"]),
    ]


def walk(value, path, found):
    if isinstance(value, dict):
        for k, v in value.items():
            if k.endswith("_v_per_dps"):
                found.append(f"{path}/{k}")
            walk(v, f"{path}/{k}", found)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            walk(v, f"{path}/{i}", found)


bad = []
checked = 0


def check(what, obj):
    global checked
    found = []
    walk(obj, "", found)
    bad.extend(f"{what}: {p}" for p in found)
    if what.startswith("range") and "null_v" in obj:
        bad.append(f"{what}: /null_v (two nulls: null_untrimmed_v, null_retrimmed_v)")
    if what.startswith("range") and "null_v" in obj.get("predicted_calibration", {}):
        bad.append(f"{what}: /predicted_calibration/null_v")
    checked += 1


for what, args in runs:
    p = subprocess.run([exe] + args, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{what}: {' '.join(args)} exited {p.returncode}: {p.stderr.strip()}")
    check(f"{what} ({args[1]})", json.loads(p.stdout))
out = os.path.join(work, "report")
p = subprocess.run([exe, "report", d150, "--trials", "100", "--quiet", "--allan-data", log, "--out", out],
                   capture_output=True, text=True)
if p.returncode != 0:
    sys.exit(f"report exited {p.returncode}: {p.stderr.strip()}")
with open(os.path.join(out, "report.json")) as f:
    check("report.json", json.load(f))
if bad:
    sys.exit("keys in V per (deg/s), or an ambiguous null:\n  " + "\n  ".join(bad))
print(f"ok: {checked} JSON outputs, no key ending _v_per_dps")
