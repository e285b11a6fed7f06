#!/usr/bin/python3
"""gyrochain.allan against the numpy cumulative-sum ADEV of scripts/bench_allan_numpy.py, both on
the same samples in memory (no file): a cold run of each, then alternating warm runs; prints the
CPU and wall times and their ratios (the warm ones as medians).

usage: PYTHONPATH=$(scripts/python) scripts/bench_allan_python.py [--json] [--threads K] [N] [FS_HZ] [SEED] [RUNS]
       (default 2000000 samples at 100 Hz, seed 7: the record of bench_allan_numpy.py --make;
       7 warm runs after the cold one). --json: one last line of JSON with the warm medians
       (numpy_cpu_s, gyrochain_cpu_s, numpy_wall_s, gyrochain_wall_s), as scripts/bench reads it.
       --threads K: gyrochain.allan(..., threads=K) (default 0, automatic: 2 where there are two cores).

numpy computes the deviations only (the same tau grid, octaves, and estimator, theory Eq. 6.1,
6.2); gyrochain.allan computes them and also the intervals, the fit of the noise terms and the
--json dict.
"""
import json
import os
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_allan_numpy  # noqa: E402
import gyrochain  # noqa: E402


def main(argv):
    as_json = "--json" in argv
    argv = [a for a in argv if a != "--json"]
    threads = 0
    if "--threads" in argv:
        i = argv.index("--threads")
        threads = int(argv[i + 1])
        del argv[i:i + 2]
    n = int(argv[1]) if len(argv) > 1 else 2_000_000
    fs = float(argv[2]) if len(argv) > 2 else 100.0
    seed = int(argv[3]) if len(argv) > 3 else 7
    runs = int(argv[4]) if len(argv) > 4 else 7
    rng = np.random.default_rng(seed)
    arw, rrw = 0.05 / np.sqrt(2.0), 1e-3  # as bench_allan_numpy.py --make
    y = arw * np.sqrt(fs) * rng.standard_normal(n) + np.cumsum(rrw / np.sqrt(fs) * rng.standard_normal(n))
    # CPU time of this process, which a shared machine's load inflates less than the wall time;
    # both are printed.
    def timed(f):
        t, c = time.perf_counter(), time.process_time()
        r = f()
        return r, time.process_time() - c, time.perf_counter() - t

    ms = bench_allan_numpy.grid(n, 0)
    # A cold run of each (fresh pages), then `runs` alternating warm runs, whose medians are
    # compared: on a shared machine single runs scatter by 30 % and more.
    warm_np, warm_gc = [], []
    for k in range(1 + runs):
        dev_numpy, c_np, w_np = timed(lambda: bench_allan_numpy.oadev(y, ms))
        a, c_gc, w_gc = timed(lambda: gyrochain.allan(y, fs, threads=threads))
        if k == 0:
            worst = float(np.max(np.abs(a.deviations / dev_numpy - 1.0)))
            print("cold: %d samples at %g Hz, %d taus; largest relative difference of the deviations %.2g"
                  % (n, fs, len(ms), worst))
            print("  numpy cumsum ADEV   %.4f s CPU, %.4f s wall" % (c_np, w_np))
            print("  gyrochain.allan     %.4f s CPU, %.4f s wall (with intervals and the fits)" % (c_gc, w_gc))
            print("  ratio               %.1f x CPU, %.1f x wall" % (c_np / c_gc, w_np / w_gc))
        else:
            warm_np.append((c_np, w_np))
            warm_gc.append((c_gc, w_gc))
    med = lambda xs, i: statistics.median(x[i] for x in xs)  # noqa: E731
    print("warm, median of %d alternating runs:" % runs)
    print("  numpy cumsum ADEV   %.4f s CPU, %.4f s wall" % (med(warm_np, 0), med(warm_np, 1)))
    print("  gyrochain.allan     %.4f s CPU, %.4f s wall" % (med(warm_gc, 0), med(warm_gc, 1)))
    print("  ratio               %.1f x CPU, %.1f x wall (threads=%d)" % (med(warm_np, 0) / med(warm_gc, 0),
                                                                         med(warm_np, 1) / med(warm_gc, 1), threads))
    if as_json:
        print(json.dumps({"samples": n, "taus": len(ms), "runs": runs,
                          "numpy_cpu_s": med(warm_np, 0), "gyrochain_cpu_s": med(warm_gc, 0),
                          "numpy_wall_s": med(warm_np, 1), "gyrochain_wall_s": med(warm_gc, 1)}))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
