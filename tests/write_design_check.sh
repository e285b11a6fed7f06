#!/bin/sh
# usage: write_design_check.sh GYROCHAIN CMD ARGS...
# Runs `GYROCHAIN CMD designs/adxrs150_asymmetric.json ARGS --write-design TMP --json`, then
# `info TMP --json`, and checks that the written design gives the figures the calculator printed.
set -e
bin=$1; cmd=$2; shift 2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" "$cmd" designs/adxrs150_asymmetric.json "$@" --write-design "$tmp/out.json" --json > "$tmp/calc.json"
"$bin" info "$tmp/out.json" --json > "$tmp/info.json"
python3 - "$cmd" "$tmp/calc.json" "$tmp/info.json" <<'PY'
import json, sys
cmd, calc, info = sys.argv[1], json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
info.update(info["components"])
def close(a, b, what, rel=1e-9):
    if abs(a - b) > rel * max(abs(b), 1e-12):
        sys.exit(f"{cmd}: {what}: calculator {b!r}, info on the written design {a!r}")
    print(f"{cmd}: {what} {a!r} == {b!r}")
assert calc["design_written"], "no design_written"
if cmd == "cout":
    best = min((c for c in calc["candidates"] if c["series"] == calc["series"]), key=lambda c: abs(c["error_percent"]))
    close(info["cout_f"], best["cout_f"], "cout_f", 0)
    close(info["bandwidth_hz"], best["bandwidth_hz"], "bandwidth_hz")
elif cmd == "rnull":
    close(info["rnull_ohm"], calc["rnull_e96_ohm"], "rnull_ohm", 0)
    assert info["rnull_to"] == calc["rnull_to"], (info["rnull_to"], calc["rnull_to"])
    close(info["null_v"], calc["null_result_v"], "null_v")
    close(info["range_min_dps"], calc["range_min_dps"], "range_min_dps")
    close(info["range_max_dps"], calc["range_max_dps"], "range_max_dps")
elif cmd == "range":
    close(info["rext_ohm"], calc["rext_ohm"], "rext_ohm", 0)
    close(info["cout_f"], calc["cout_restore_e12_f"], "cout_f", 0)
    close(info["bandwidth_hz"], calc["cout_restore_e12_bandwidth_hz"], "bandwidth_hz")
    close(info["sensitivity_mv_per_dps"], calc["sensitivity_mv_per_dps"], "sensitivity_mv_per_dps")
    if calc["rnull_retrim_e96_ohm"] is not None:
        close(info["rnull_ohm"], calc["rnull_retrim_e96_ohm"], "rnull_ohm", 0)
        assert info["rnull_to"] == calc["rnull_retrim_to"]
        # the calculator gives the range with the exact re-trim; the E96 part is within its 1 % step
        close(info["range_min_dps"], calc["range_retrimmed_min_dps"], "range_min_dps", 1e-2)
else:
    sys.exit("unknown command " + cmd)
PY
