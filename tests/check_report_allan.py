#!/usr/bin/env python3
"""The report's Allan section on a measured log (report --allan-data) against `gyrochain allan
--json` on the same file with the same design: the same points and terms, called "measured"; a
report without --allan-data calls its record simulated.

usage: check_report_allan.py REPORT_DIR ALLAN_JSON [SIMULATED_REPORT_DIR]
"""
import json
import math
import os
import sys

report_dir, allan_path = sys.argv[1], sys.argv[2]
with open(os.path.join(report_dir, "report.json")) as f:
    r = json.load(f)
with open(allan_path) as f:
    a = json.load(f)
got = r["allan"]
assert got is not None, "report.json has no allan section"
assert got["measured"] is True, got["measured"]
assert got["file"] == a["file"], (got["file"], a["file"])
assert got["column"] == a["column"], (got["column"], a["column"])
# Where the rate came from, in allan --json's words (the report holds it as an FsSource).
assert got["fs_source"] == a["fs_source"] == "time column time_s", (got["fs_source"], a["fs_source"])


def same(x, y, what):
    if x is None or y is None:
        assert x is None and y is None, f"{what}: {x} vs {y}"
        return
    assert math.isclose(x, y, rel_tol=1e-12, abs_tol=0.0), f"{what}: report {x} vs allan {y}"


for key in ("samples", "fs_hz", "arw_dps_per_rt_s", "noise_density_dps_per_rthz", "bias_instability_dps",
            "bias_instability_tau_s", "rrw_dps_per_rt_s", "min_fit_tau_s", "adev_min_dps"):
    same(got[key], a[key], key)
assert got["min_fit_tau_source"] == a["min_fit_tau_source"] == "response", (got["min_fit_tau_source"],
                                                                            a["min_fit_tau_source"])
assert len(got["points"]) == len(a["points"]) > 5, (len(got["points"]), len(a["points"]))
for i, (p, q) in enumerate(zip(got["points"], a["points"])):
    for key in ("tau_s", "adev_dps", "ci_low_dps", "ci_high_dps"):
        same(p[key], q[key], f"points/{i}/{key}")
    assert p["fitted"] == q["fitted"], f"points/{i}/fitted"
# A static ADXRS150 log: the white-noise density the design file states, within the interval.
n = a["terms"]["N"]
assert n["low"] <= got["arw_dps_per_rt_s"] <= n["high"], n
with open(os.path.join(report_dir, "report.html"), encoding="utf-8") as f:
    html = f.read()
assert "Allan deviation (measured)" in html, "the Allan figure is not called measured"
assert "Allan deviation: measured log " + a["file"] in html, "the HTML does not name the measured log"
assert "simulated zero-rate record" not in html, "the measured report still speaks of a simulated record"
if len(sys.argv) > 3:
    with open(os.path.join(sys.argv[3], "report.json")) as f:
        s = json.load(f)["allan"]
    assert s["measured"] is False and s["file"] is None, (s["measured"], s["file"])
    with open(os.path.join(sys.argv[3], "report.html"), encoding="utf-8") as f:
        sim = f.read()
    assert "Allan deviation (simulated)" in sim and "(measured)" not in sim, "the simulated report's Allan title"
print(f"report allan ok: {len(a['points'])} points, N = {got['arw_dps_per_rt_s']:.5g} deg/s/sqrt(s), measured")
