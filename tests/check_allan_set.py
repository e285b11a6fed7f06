#!/usr/bin/env python3
"""`allan --design D --set NAME=VALUE` reads the one design with its changes everywhere (issue 25):
the conversion and the poles that limit the fit (Eq. 6.12) both come from it. Before the fix the
poles came from the unchanged file. The same command on a copy of D with the value written into
it must give the same figures, and they must differ from those of D unchanged (the change moves
the output pole from 40 Hz to 0.4 Hz, so the fit's lower limit moves).

usage: check_allan_set.py GYROCHAIN LOG.csv SCRATCH_DIR   (run from the project directory)
"""
import json
import pathlib
import subprocess
import sys

gyro, log, scratch = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3])
design, name, value = "designs/adxrs150.json", "cout", "2.2u"
scratch.mkdir(parents=True, exist_ok=True)
copy = json.loads(pathlib.Path(design).read_text(encoding="utf-8"))
copy["external"][name]["value"] = value
copied = scratch / "adxrs150_cout_2u2.json"
copied.write_text(json.dumps(copy, indent=2), encoding="utf-8")


def allan(*args):
    out = subprocess.run([gyro, "allan", log, "--column", "output_v", *args, "--json"], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"check_allan_set: allan {' '.join(args)} failed ({out.returncode}): {out.stderr.strip()}")
    return json.loads(out.stdout)


with_set = allan("--design", design, "--set", f"{name}={value}")
written = allan("--design", str(copied))
plain = allan("--design", design)
# Figures the poles decide: the white-noise shape limit, the fit's shortest tau and its source,
# and which tau points are fitted.
def pole_figures(j):
    return {"white_shape_limit": j["white_shape_limit"], "min_fit_tau_s": j["min_fit_tau_s"],
            "min_fit_tau_source": j["min_fit_tau_source"],
            "fitted": [(p["tau_s"], p["fitted"]) for p in j["points"]]}

fail = []
a, b, c = pole_figures(with_set), pole_figures(written), pole_figures(plain)
for key in a:
    if a[key] != b[key]:
        fail.append(f"{key}: --set {name}={value} gives {a[key]!r}, the file with that value {b[key]!r}")
if a["white_shape_limit"] == c["white_shape_limit"] or a["min_fit_tau_s"] == c["min_fit_tau_s"]:
    fail.append(f"--set {name}={value} leaves the pole figures of {design} unchanged "
                f"(white_shape_limit {a['white_shape_limit']!r}, min_fit_tau_s {a['min_fit_tau_s']!r}): "
                "the poles were taken from the unchanged file")
# The conversion (null and sensitivity) is the changed design's too: the ARW agrees to rounding.
arw_a, arw_b = with_set["arw_dps_per_rt_s"], written["arw_dps_per_rt_s"]
if arw_a is None or arw_b is None or abs(arw_a - arw_b) > 1e-9 * abs(arw_b):
    fail.append(f"arw_dps_per_rt_s: --set gives {arw_a!r}, the file {arw_b!r}")
for f in fail:
    print("check_allan_set: " + f)
sys.exit(1 if fail else 0)
