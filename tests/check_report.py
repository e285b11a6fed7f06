#!/usr/bin/env python3
"""Check a report directory: report.json has every section with real numbers, and each figure's
CSV, gnuplot script and SVG exist and are not empty."""
import json, os, sys

d = sys.argv[1]
r = json.load(open(os.path.join(d, "report.json")))
for key in ("info", "response", "step", "bill_of_materials", "calibration", "allan", "tolerance", "figures", "data_source"):
    assert key in r and r[key] is not None, f"report.json lacks {key}"
assert abs(r["info"]["sensitivity_mv_per_dps"] - 12.5) < 1e-9, r["info"]["sensitivity_mv_per_dps"]
assert r["data_simulated"] is True
cal = r["calibration"]
assert cal["readings"] == 50, cal["readings"]
assert 12.0 < cal["mean_sensitivity_mv_per_dps"] < 13.0
assert r["allan"]["arw_dps_per_rt_s"] is not None
names = [f["name"] for f in r["figures"]]
for want in ("bode", "step", "fig5_rate_vs_voltage", "fig6_errors", "residuals", "allan", "tolerance_histograms", "tolerance_contributions"):
    assert want in names, f"figure {want} missing"
for f in r["figures"]:
    for k in ("csv", "script", "svg"):
        p = os.path.join(d, f[k])
        assert os.path.getsize(p) > 100, f"{p} is empty"
html = open(os.path.join(d, "report.html")).read()
assert "simulated" in html and html.count("<figure") == len(r["figures"])
# No self-test figures for the ADXRS150, so no production-test section (the 6xx reports have one).
assert r["info"]["self_test"] is None and 'id="self-test"' not in html
# The bill of materials: report.json's lines, each a row of the HTML's table with its value.
bom = r["bill_of_materials"]
refs = [b["ref"] for b in bom]
assert "COUT" in refs and "CMID" in refs, refs
assert '<h2 id="bom">' in html
table = html[html.index('<table class="bom">'):]
table = table[:table.index("</table>")]
assert table.count("<tr>") == len(bom) + 1, table
for b in bom:
    assert f'<td class="l">{b["ref"]}</td>' in table and b["value_text"] in table, b
# Simulated data are never called measured (the user's readings are, see report_measured).
assert "measured" not in html.lower(), html[max(0, html.lower().index("measured") - 200):][:400]
assert "Calibration (simulated data)" in html and "title 'simulated readings'" in open(os.path.join(d, "fig5_rate_vs_voltage.gp")).read()
# The Bode labels and the step axis: tests/check_report_figures.py, on every shipped design.
print(f"report ok: {len(names)} figures, {cal['readings']} readings")
