#!/usr/bin/python3
"""How often N's interval from gyrochain.allan holds the true N: the figures of docs/calibration.md
("How good the intervals are"), on the seeded numpy records of tests/python/test_imu_logs.py's
test_n_interval_holds_the_truth_at_its_level (white rate noise, sigma 0.5 per sample at 200 Hz,
seeds 1000 to 1000 + RECORDS - 1, a rate random walk of RRW per sample added where RRW > 0).

usage: PYTHONPATH=$(scripts/python) scripts/allan_coverage.py [RECORDS]
Prints, per set: the records whose N is identified, the share of them inside N's 68.3 % interval
and inside twice it (95.4 %), and how many had the fit's start set by the data's slope test
(min_fit_tau_source "data": the leading tau cut as filter-shaped), and on how many K is identified.
"""
import math
import sys

import numpy as np

import gyrochain

# (samples, rrw per sample): the test's three sets, then white plus a strong random walk on a
# short record (crossover near 2 s of the 100 s record), where N can go unidentified.
SETS = [(20000, 0.0), (4000, 0.0), (60000, 1e-3), (20000, 2e-3)]


def coverage(samples, rrw, records, fs=200.0, sigma=0.5):
    truth = sigma / math.sqrt(fs)
    inside1 = inside2 = identified = cut = k_identified = 0
    for seed in range(records):
        rng = np.random.default_rng(1000 + seed)
        y = sigma * rng.standard_normal(samples)
        if rrw:
            y += np.cumsum(rrw * rng.standard_normal(samples))
        j = gyrochain.allan(y, fs).json
        cut += j["min_fit_tau_source"] == "data"
        k_identified += j["terms"]["K"]["value"] is not None
        term = j["terms"]["N"]
        if term["value"] is None:
            continue
        identified += 1
        inside1 += term["low"] <= truth <= term["high"]
        # twice the stated standard error, (high - low)/2 each side
        inside2 += abs(term["value"] - truth) <= term["high"] - term["low"]
    return identified, inside1, inside2, cut, k_identified


def main(argv):
    records = int(argv[1]) if len(argv) > 1 else 200
    for samples, rrw in SETS:
        ident, in1, in2, cut, k = coverage(samples, rrw, records)
        print("%6d samples, rrw %-6g: N identified on %d of %d; inside 68.3 %%: %.1f %%, inside 2x: %.1f %%; "
              "start set by the data's slope test on %d; K identified on %d" % (samples, rrw, ident, records,
                                                                             100.0 * in1 / max(ident, 1),
                                                                             100.0 * in2 / max(ident, 1), cut, k))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
