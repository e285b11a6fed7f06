#!/usr/bin/env python3
"""Check the design-review sections of a report directory against its own report.json:
   check_report_review.py DIR adc           the ADC section names the node and shows the budget
   check_report_review.py DIR requirements pass|fail [DESIGN_JSON]
                                            the requirements table has every row with pass/FAIL,
                                            overall pass or fail as given, and (with the output of
                                            `gyrochain design --json`) the same rows and yield
   check_report_review.py DIR measured      readings given by the user are called measured"""
import json, os, re, sys

d, what = sys.argv[1], sys.argv[2]
r = json.load(open(os.path.join(d, "report.json")))
html = open(os.path.join(d, "report.html")).read()


def section(anchor):
    i = html.index(f'<h2 id="{anchor}">')
    j = html.find("<h2", i + 1)
    return html[i:j]


if what == "adc":
    a = r["adc"]
    assert a is not None, "report.json has no adc"
    assert a["output_node"] == r["info"]["output_node"], a["output_node"]
    s = section("adc")
    assert f'<code>{a["output_node"]}</code>' in s
    for label, text in (("LSB", f'{a["lsb_v"] * 1e3:.4g} mV = {a["lsb_dps"]:.4g} °/s'),
                        ("span", f'{a["span_used_percent"]:.3g} %'),
                        ("null", f'{a["null_codes"]:.1f} codes'),
                        ("attenuation", f'{a["attenuation_nyquist_db"]:.2f} dB'),
                        ("folded", f'{a["noise_folded_dps"]:.4g} °/s rms'),
                        ("rms LSB", f'{a["noise_rms_lsb"]:.3g} LSB rms'),
                        ("effective", f'{a["effective_bits"]:.2f} bits')):
        assert text in s, f"ADC section lacks {label}: {text}"
    print(f'adc ok: node {a["output_node"]}, {a["effective_bits"]:.2f} effective bits')
elif what == "measured":
    # The user's readings are called measured; the simulated report's wording is not used.
    assert r["data_simulated"] is False
    assert "Calibration (measured data)" in html and "not taken on a rate table" not in html
    assert "title 'measured readings'" in open(os.path.join(d, "fig5_rate_vs_voltage.gp")).read()
    print("measured ok")
else:
    req = r["requirements"]
    assert req is not None, "report.json has no requirements"
    s = section("requirements")
    rows = re.findall(r'<tr class="(pass|fail)"><td class="l">(.*?)</td>', s)
    assert len(rows) == len(req["rows"]), (len(rows), len(req["rows"]))
    for (cls, text), row in zip(rows, req["rows"]):
        assert cls == ("pass" if row["pass"] else "fail"), row
        assert text == row["requirement"].replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;"), (text, row)
    y = req["yield"]
    assert f'Yield {y["percent"]:.2f} %' in s
    assert ("Overall: <b>pass</b>" in s) == req["pass"]
    want = sys.argv[3]
    assert req["pass"] == (want == "pass"), f'overall {req["pass"]}, expected {want}: {req["rows"]}'
    if want == "fail":
        assert any(not row["pass"] for row in req["rows"]) and "<td class=\"l\">FAIL</td>" in s
    if len(sys.argv) > 4:
        # The same rows and yield `gyrochain design --json` printed for the design it wrote.
        design = json.load(open(sys.argv[4]))
        assert req["rows"] == design["requirements"], (req["rows"], design["requirements"])
        assert req["yield"] == design["yield"], (req["yield"], design["yield"])
    print(f'requirements ok: {len(rows)} rows, yield {y["percent"]:.2f} %')
