#!/usr/bin/python3
"""numpy baseline for `gyrochain allan`: numpy.loadtxt plus cumulative-sum overlapping ADEV.

usage: bench_allan_numpy.py DATA.csv COLUMN FS_HZ [PER_DECADE]
       bench_allan_numpy.py --make DATA.csv N FS_HZ SEED   (write a white + random-walk record)

Computes the same tau grid as gyrochain (octaves, or round(10^(i/p)) without repeats, m <= N/2)
and the same estimator (docs/theory.md Eq. 6.1, 6.2). Prints tau, adev and the wall time of the
load and of the ADEV, so it can be timed against `gyrochain allan` on the same file.
"""
import sys
import time

import numpy as np


def grid(n, per_decade):
    m_max = n // 2
    out = []
    if per_decade == 0:
        m = 1
        while m <= m_max:
            out.append(m)
            m *= 2
        return out
    i = 0
    while True:
        m = int(np.floor(10.0 ** (i / per_decade) + 0.5))
        if m > m_max:
            return out
        if not out or out[-1] != m:
            out.append(m)
        i += 1


def oadev(y, ms):
    x = np.concatenate(([0.0], np.cumsum(y - y.mean())))
    n = y.size
    res = []
    for m in ms:
        d = x[2 * m:] - 2.0 * x[m:n + 1 - m] + x[:n + 1 - 2 * m]
        res.append(np.sqrt(np.dot(d, d) / (2.0 * m * m * d.size)))
    return np.array(res)


def main(argv):
    if argv[1] == "--make":
        path, n, fs, seed = argv[2], int(argv[3]), float(argv[4]), int(argv[5])
        rng = np.random.default_rng(seed)
        arw, rrw = 0.05 / np.sqrt(2.0), 1e-3  # deg/s/sqrt(s)
        y = arw * np.sqrt(fs) * rng.standard_normal(n) + np.cumsum(rrw / np.sqrt(fs) * rng.standard_normal(n))
        np.savetxt(path, np.column_stack((np.arange(n) / fs, y)), fmt=["%.4f", "%.9e"], delimiter=",",
                   header="time_s,rate_dps", comments="")
        return 0
    path, column, fs = argv[1], argv[2], float(argv[3])
    per_decade = int(argv[4]) if len(argv) > 4 else 0
    t0 = time.perf_counter()
    with open(path) as f:
        header = f.readline().strip().split(",")
    col = [h.strip().strip('"') for h in header].index(column)
    y = np.loadtxt(path, delimiter=",", skiprows=1, usecols=(col,), comments="#")
    t1 = time.perf_counter()
    ms = grid(y.size, per_decade)
    a = oadev(y, ms)
    t2 = time.perf_counter()
    for m, v in zip(ms, a):
        print(f"{m / fs:.6g},{v:.10g}")
    print(f"# samples {y.size}, tau points {len(ms)}, load {t1 - t0:.3f} s, oadev {t2 - t1:.3f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
