#!/usr/bin/env python3
"""Allan on a real codes log (issue 13 item 6): a zero-rate record of the ADC design written by
`gyrochain simulate` has the ADC node's volts (output_v) and the ADC's codes (adc_code). Read as
codes through the design's ADC (`allan --codes --design`) and as volts (`allan --design`), the two
analyses see the same noise plus the ADC's rounding, a white error of variance LSB^2/12 per
sample (LSB in deg/s from `info --json`, the ADC budget): so the same tau, the same fit range and
the same terms identified, the shortest tau's sigma^2 larger by LSB^2/12, and N^2 larger by
q = LSB^2/(12 fs) (white noise of per-sample variance v gives sigma^2(tau) = v/(fs tau)). The
difference also carries the rounding error's random cross term with the noise: over seeds 1-6 of
this 300 s record, N^2 grew by -1.4 q to 4.1 q (0.25 q to 2.1 q at 2000 s), so N^2 is held to q
within 5 q, and N to 0.2 % (N's own interval is +-1.2 %: the rounding is ten times below it).
`report --allan-data LOG [--allan-codes]` gives the numbers `allan` gives, bit for bit.

usage: check_allan_codes.py GYROCHAIN WORKDIR   (run from the project directory)
"""
import json
import math
import os
import subprocess
import sys

exe, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
design = "designs/adxrs150_adc.json"
log = os.path.join(work, "zero_codes.csv")


def run(*args):
    p = subprocess.run([exe, *args], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(args)} exited {p.returncode}: {p.stderr.strip()}")
    return p.stdout


run("simulate", design, "--constant", "0", "--duration", "300", "--seed", "1", "--out", log)
with open(log) as f:
    header = f.readline().strip().split(",")
assert "adc_code" in header and "output_v" in header, header
adc = json.loads(run("info", design, "--json"))["adc"]
codes = json.loads(run("allan", log, "--column", "adc_code", "--codes", "--design", design, "--json"))
volts = json.loads(run("allan", log, "--column", "output_v", "--design", design, "--json"))

# The same record, grid and fit range.
for key in ("samples", "fs_hz", "min_fit_tau_s", "min_fit_tau_source"):
    assert codes[key] == volts[key], (key, codes[key], volts[key])
assert codes["conversion"]["input_unit"] == "code" and volts["conversion"]["input_unit"] == "V"
assert [p["fitted"] for p in codes["points"]] == [p["fitted"] for p in volts["points"]]
assert sum(p["fitted"] for p in codes["points"]) >= 5, "too few fitted tau"
# The same terms identified.
for t in ("Q", "N", "B", "K", "R"):
    assert (codes["terms"][t]["value"] is None) == (volts["terms"][t]["value"] is None), (t, codes["terms"][t],
                                                                                         volts["terms"][t])
assert codes["arw_dps_per_rt_s"] is not None

lsb, fs = adc["lsb_dps"], codes["fs_hz"]
# tau = 1/fs: sigma^2 of the codes is the volts' plus LSB^2/12 (the noise is 3.8 LSB rms, so the
# rounding error is uniform and independent of it), to 2 % (measured 0.6 % or less, seeds 1-6).
rounding = lsb * lsb / 12.0
d0 = codes["points"][0]["adev_dps"] ** 2 - volts["points"][0]["adev_dps"] ** 2
assert abs(d0 - rounding) <= 0.02 * rounding, f"shortest tau: sigma^2 grows by {d0:.4g}, LSB^2/12 = {rounding:.4g}"
# N^2 grows by q = LSB^2/(12 fs), within 5 q.
q = rounding / fs
n_c, n_v = codes["arw_dps_per_rt_s"], volts["arw_dps_per_rt_s"]
dn2 = n_c * n_c - n_v * n_v
assert abs(dn2 - q) <= 5.0 * q, f"N^2 grows by {dn2:.4g}, the rounding's q = {q:.4g}"
assert abs(n_c / n_v - 1.0) <= 0.002, (n_c, n_v)  # so N agrees to 0.2 %

# The report's Allan section on the same log, codes and volts: allan's numbers bit for bit.
for what, extra, ref in (("codes", ["--allan-column", "adc_code", "--allan-codes"], codes),
                         ("volts", ["--allan-column", "output_v"], volts)):
    out = os.path.join(work, "report_" + what)
    run("report", design, "--allan-data", log, *extra, "--trials", "100", "--quiet", "--out", out)
    with open(os.path.join(out, "report.json")) as f:
        a = json.load(f)["allan"]
    assert a["measured"] is True and a["column"] == ref["column"], (a["measured"], a["column"])
    for key in ("samples", "fs_hz", "arw_dps_per_rt_s", "noise_density_dps_per_rthz", "bias_instability_dps",
                "rrw_dps_per_rt_s", "min_fit_tau_s"):
        assert a[key] == ref[key], (what, key, a[key], ref[key])
    assert [p["adev_dps"] for p in a["points"]] == [p["adev_dps"] for p in ref["points"]], what
    assert ("ADC codes" in a["record"]) == (what == "codes"), a["record"]

print(f"allan codes ok: N {n_c:.6g} (codes) vs {n_v:.6g} (volts) deg/s/sqrt(s), N^2 grows by {dn2:.3g} "
      f"against q = LSB^2/(12 fs) = {q:.3g}; shortest tau sigma^2 by {d0:.4g} against LSB^2/12 = {rounding:.4g}")
