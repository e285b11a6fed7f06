#!/usr/bin/env python3
"""Check a report directory: report.json has every section with real numbers, and each figure's
CSV, gnuplot script and SVG exist and are not empty."""
import json, os, sys

d = sys.argv[1]
r = json.load(open(os.path.join(d, "report.json")))
for key in ("info", "response", "step", "calibration", "allan", "tolerance", "figures", "data_source"):
    assert key in r and r[key] is not None, f"report.json lacks {key}"
assert abs(r["info"]["sensitivity_v_per_dps"] - 0.0125) < 1e-12, r["info"]["sensitivity_v_per_dps"]
assert r["data_simulated"] is True
cal = r["calibration"]
assert cal["readings"] == 50, cal["readings"]
assert 12.0 < cal["mean_sensitivity_mv_per_dps"] < 13.0
assert r["allan"]["arw_dps_per_rt_s"] is not None
names = [f["name"] for f in r["figures"]]
for want in ("bode", "step", "fig5_rate_vs_voltage", "fig6_errors", "residuals", "allan", "tolerance_histograms"):
    assert want in names, f"figure {want} missing"
for f in r["figures"]:
    for k in ("csv", "script", "svg"):
        p = os.path.join(d, f[k])
        assert os.path.getsize(p) > 100, f"{p} is empty"
html = open(os.path.join(d, "report.html")).read()
assert "simulated" in html and html.count("<figure") == len(r["figures"])
print(f"report ok: {len(names)} figures, {cal['readings']} readings")
