#!/usr/bin/env python3
"""report.html's "Allan deviation per tau" table shows, row by row, the noise type report.json
identifies at each tau (alpha, name, method): the per-tau identification of docs/theory.md
Eq. 6.14 in the report (issue 30).  usage: check_report_allan_points.py REPORT_DIR"""
import html
import json
import re
import sys

d = sys.argv[1]
points = json.load(open(f"{d}/report.json"))["allan"]["points"]
page = open(f"{d}/report.html", encoding="utf-8").read()
m = re.search(r'<table class="allan-points">(.*?)</table>', page, re.S)
if not m:
    sys.exit("report.html has no allan-points table")
rows = re.findall(r"<tr><td>(.*?)</tr>", m.group(1), re.S)
if len(rows) != len(points):
    sys.exit(f"{len(rows)} rows in the table, {len(points)} points in report.json")
named = 0
for row, p in zip(rows, points):
    cells = [html.unescape(c) for c in re.findall(r"<td[^>]*>(.*?)</td>", "<td>" + row, re.S)]
    alpha, noise, method = cells[5], cells[6], cells[8]
    if p["alpha"] is None:
        ok = alpha == "–" and noise == "not identified"
    else:
        ok = alpha == f"{p['alpha']:+d}" and noise == p["noise"] and method == p["noise_method"]
        named += 1
    if not ok:
        sys.exit(f"tau {p['tau_s']}: table says {alpha} {noise} {method}, report.json {p['alpha']} {p['noise']} {p['noise_method']}")
if named == 0:
    sys.exit("no point has an identified type")
print(f"{len(rows)} rows, {named} with an identified type, as in report.json")
