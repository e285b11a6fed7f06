"""Whole-process rows for scripts/bench beyond its own: cases() gives comparisons against a
reference tool, (name, gyrochain command, reference name, reference command, target ratio or None);
limits() gives whole processes held to a wall time and a peak memory, (name, command, limit s,
limit bytes or None, runs, prepare: called once before the row runs, or None)."""
import json
import os
import subprocess


def sh(cmd):
    subprocess.run(cmd, shell=True, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def cases(gyro, root, tmp):
    out = []
    design = f"{root}/designs/adxrs150.json"
    # 1000 s at 1 kHz with noise, trace written, against ngspice's transient of the same deck.
    deck = f"{tmp}/tran.cir"
    sh(f"{gyro} spice {design} --tran 1m:1000 --rate 100 --wrdata {tmp}/tran.txt --out {deck}")
    out.append(("simulate 1000 s at 1 kHz (10^6 samples), noise on, trace CSV",
                f"{gyro} simulate {design} --constant 100 --duration 1000 --fs 1000 --out {tmp}/trace.csv",
                "ngspice `.tran 1m 1000`", f"ngspice -b {deck}", 20.0))
    # Monte Carlo: 1000 netlist trials against a 1000-run ngspice `alter` loop.
    mc = f"{tmp}/mc.cir"
    sh(f"{gyro} spice {design} --out {tmp}/base.cir")
    with open(f"{tmp}/base.cir") as f:
        base = f.read().replace(".end\n", "")
    with open(os.path.join(root, "scripts", "bench_data", "mc_control.txt")) as f:
        control = f.read()
    with open(mc, "w") as f:
        f.write(base + control)
    out.append(("tolerance, 1000 Monte Carlo trials through the netlist solver",
                f"{gyro} tolerance {design} --trials 1000 --netlist",
                "ngspice 1000-run `alter` loop (op + ac + meas)", f"ngspice -b {mc}", None))
    # Allan deviation of a 2e6-sample CSV against numpy.loadtxt + cumulative-sum OADEV.
    data = f"{tmp}/allan.csv"
    sh(f"/usr/bin/python3 {root}/scripts/bench_allan_numpy.py --make {data} 2000000 100 1")
    out.append(("allan on a 2·10^6-sample CSV (octave grid)",
                f"{gyro} allan {data} --column rate_dps --fs 100",
                "numpy loadtxt + cumsum OADEV", f"/usr/bin/python3 {root}/scripts/bench_allan_numpy.py {data} rate_dps 100",
                2.0))
    return out


# Issue 16's long log: 3.7 h at 2 kHz (26.64·10^6 rows), a rate-table run over both directions
# with 5 s ramps between twelve plateaus while the sensor warms from -40 to +85 C.
LOG_RATES_DPS = [0, 30, -30, 60, -60, 90, -90, 120, -120, 140, -140, 0]
LOG_HOLD_S, LOG_RAMP_S, LOG_FS_HZ = 1105, 5, 2000
LOG_TEMPCOS = ["part.null_tempco_v_per_k=0.4m", "part.sensitivity_tempco_percent_per_k=0.02"]


def long_log(gyro, root, tmp):
    """Write the log (simulate --out) into tmp once."""
    path = f"{tmp}/long_log.csv"
    if os.path.exists(path):
        return
    segments = []
    for i, rate in enumerate(LOG_RATES_DPS):
        if i:
            segments.append({"duration_s": LOG_RAMP_S, "end_rate_dps": rate})
        segments.append({"duration_s": LOG_HOLD_S + (LOG_RAMP_S if i == len(LOG_RATES_DPS) - 1 else 0),
                         "rate_dps": rate})
    profile = {"type": "segments", "name": "bench_long_log",
               "description": "3.7 h rate-table run, 12 plateaus, -40 to +85 C",
               "temperature": {"start_c": -40, "end_c": 85}, "segments": segments}
    with open(f"{tmp}/long_log.json", "w") as f:
        json.dump(profile, f)
    sets = " ".join(f"--set {s}" for s in LOG_TEMPCOS)
    sh(f"{gyro} simulate {root}/designs/adxrs613.json {sets} --profile {tmp}/long_log.json "
       f"--fs {LOG_FS_HZ} --out {path}")


# Issue 28: a day-long 1 kHz three-axis EuRoC log (86.4·10^6 rows, 5 GB) read by `allan` in
# bounded memory: its stamps parsed as the reader goes (int64), each axis kept as doubles.
DAY_S, DAY_FS_HZ = 86400, 1000


def day_log(root, tmp):
    """Write the log (scripts/bench_data/imu_log.awk) into tmp once."""
    path = f"{tmp}/day_euroc.csv"
    if not os.path.exists(path):
        sh(f"awk -v seconds={DAY_S} -v fs={DAY_FS_HZ} -f {root}/scripts/bench_data/imu_log.awk > {path}")
    return path


# Issue 26: every user-felt `design` within 1 s per whole process. scripts/bench has the
# 300 deg/s and 4th-order LSB examples; these are the other shipped requirements files and the
# refusals whose nearest-value searches design many variants (the slow ones of the test files).
DESIGN_ROWS = [("designs/requirements/adxrs150_no_rext.json", "shipped, phase limit"),
               ("designs/requirements/adxrs300_asymmetric.json", "shipped, REXT and RNULL"),
               ("designs/requirements/adxrs620_200dps_16bit.json", "shipped, 16 bits"),
               ("designs/requirements/adxrs150_infeasible.json", "shipped, refused"),
               ("tests/data/bad/requirements_window_yield.json", "refused, the window max search"),
               ("tests/data/bad/requirements_widest_514_unrelaxed.json", "refused, the tolerance search"),
               ("tests/data/bad/requirements_alias_window.json", "refused, the alias window search"),
               ("tests/data/requirements_alias_infeasible.json", "refused, the sample rate search"),
               ("tests/data/requirements_nearest_yield.json", "refused, a yield shortfall's tolerance search")]
REFUSED = {f for f, why in DESIGN_ROWS if why.startswith("refused") or why.endswith("refused")}


def limits(gyro, root, tmp):
    # A refusal exits 2 (bench counts any other exit as a failure): through sh, which succeeds
    # only on that code; its start (a few ms) is timed with it.
    def design_cmd(f):
        cmd = f"{gyro} design {root}/{f} --out {tmp}/d.json"
        return f"sh -c '{cmd} 2>/dev/null; test $? -eq 2'" if f in REFUSED else cmd
    out = [(f"`design {os.path.basename(f)}` ({why}), whole process", design_cmd(f), 1.0, None, 3, None)
           for f, why in DESIGN_ROWS]
    log = f"{tmp}/long_log.csv"
    design = f"{root}/designs/adxrs613.json"
    duration_s = len(LOG_RATES_DPS) * (LOG_HOLD_S + LOG_RAMP_S)
    what = f"{duration_s / 3600:.1f} h log at {LOG_FS_HZ / 1e3:g} kHz ({duration_s * LOG_FS_HZ / 1e6:.2f}·10^6 rows)"
    prepare = lambda: long_log(gyro, root, tmp)
    return out + [(f"`calibrate --log` with a quadratic temperature fit, {what}",
             f"{gyro} calibrate {log} --log --design {design} --temperature-column temperature_c "
             f"--temp-model quadratic --json", 15.0, 2e9, 3, prepare),
            (f"`allan` of output_v through the design, {what}",
             f"{gyro} allan {log} --column output_v --design {design} --json", 10.0, 2e9, 3, prepare),
            (f"`allan` of a day-long {DAY_FS_HZ / 1e3:g} kHz three-axis EuRoC log ({DAY_S * DAY_FS_HZ / 1e6:.1f}·10^6 rows)",
             f"{gyro} allan {tmp}/day_euroc.csv --json", 300.0, 4.5e9, 1, lambda: day_log(root, tmp))]
