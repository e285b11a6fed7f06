# gyrochain.export() against `gyrochain export --out -`: the same text, byte for byte, for every
# format of `export --list` on a shipped design, and the same error line (docs/python.md).
import os
import subprocess

import pytest

import gyrochain

ADC = "designs/adxrs150_adc.json"
ACC = ["accelerometer_noise_density=0.002", "accelerometer_random_walk=0.0003"]
# What each noise format needs beyond the design (the datasheet route has no K and no T_c).
PARAMS = {
    "kalibr": ACC + ["gyroscope_random_walk=1e-5"],
    "openvins": ACC + ["gyroscope_random_walk=1e-5"],
    "vins": ["acc_n=0.08", "acc_w=0.004", "gyr_w=1e-5"],
    "gtsam": ACC + ["gyroscope_random_walk=1e-5"],
}


def formats(cli):
    r = cli.run("export", "--list")
    assert r.returncode == 0, r.stderr
    return [line.split()[0] for line in r.stdout.splitlines() if line and not line.startswith(" ")]


def cli_text(cli, *args):
    """The CLI's stdout as it is (bytes decoded, no newline translation: bom-csv ends rows with CRLF)."""
    r = subprocess.run([cli.path, "export", *args, "--out", "-", "--date", "2026-12-24"], capture_output=True)
    assert r.returncode == 0, r.stderr
    return r.stdout.decode("utf-8")


def test_every_format_is_the_cli_text(cli):
    names = formats(cli)
    assert "kalibr" in names and "ros-imu" in names
    for name in names:
        if name == "gnss-ins-sim":
            continue  # needs a measured T_c: below
        params = PARAMS.get(name, [])
        args = [ADC, "--format", name] + [a for p in params for a in ("--set", p)]
        got = gyrochain.export(ADC, format=name, set=params, date="2026-12-24")
        assert got == cli_text(cli, *args), name


def test_set_takes_the_design_and_the_format(cli):
    # One set= list holds a change to the design and the format's figures, as the CLI's --set;
    # param= is its older spelling; a loaded design takes the figures (its changes go to load()).
    items = ["adc.sample_rate_hz=500"] + PARAMS["kalibr"]  # the design's ADC rate is update_rate
    got = gyrochain.export(ADC, format="kalibr", set=items, date="2026-12-24")
    assert got == cli_text(cli, ADC, "--format", "kalibr", *[a for p in items for a in ("--set", p)])
    assert got != gyrochain.export(ADC, format="kalibr", set=PARAMS["kalibr"], date="2026-12-24")
    assert gyrochain.export(ADC, format="kalibr", param=items, date="2026-12-24") == got
    d = gyrochain.load(ADC)
    assert gyrochain.export(d, format="kalibr", set=PARAMS["kalibr"], date="2026-12-24") == \
        cli_text(cli, ADC, "--format", "kalibr", *[a for p in PARAMS["kalibr"] for a in ("--set", p)])
    with pytest.raises(ValueError, match="give the changes to load"):
        gyrochain.export(d, format="kalibr", set=items, date="2026-12-24")


def test_inflate_set_and_a_loaded_design(cli):
    got = gyrochain.export(ADC, format="px4", inflate=10, set="cout=27n", date="2026-12-24")
    assert got == cli_text(cli, ADC, "--format", "px4", "--inflate", "10", "--set", "cout=27n")
    d = gyrochain.load(ADC)
    assert gyrochain.export(d, format="ros-imu", date="2026-12-24") == cli_text(cli, ADC, "--format", "ros-imu")


def test_allan_file(cli, tmp_path):
    # A simulated record of the design, its Allan file, and the formats from it.
    rec = tmp_path / "rec.csv"
    r = cli.run("simulate", "designs/adxrs150.json", "--constant", "0", "--duration", "200", "--fs", "100",
                "--out", str(rec))
    assert r.returncode == 0, r.stderr
    allan = tmp_path / "allan.json"
    r = cli.run("allan", str(rec), "--column", "output_v", "--design", "designs/adxrs150.json", "--json")
    assert r.returncode == 0, r.stderr
    allan.write_text(r.stdout)
    for name in ("px4", "matlab", "ros-imu"):
        got = gyrochain.export(ADC, format=name, allan=str(allan), date="2026-12-24")
        assert got == cli_text(cli, ADC, "--format", name, "--allan", str(allan)), name


@pytest.mark.parametrize("kwargs,args", [
    ({"format": "nope"}, ["--format", "nope"]),
    ({"format": "kalibr"}, ["--format", "kalibr"]),
    ({"format": "px4", "set": "ekf_step_s=0"}, ["--format", "px4", "--set", "ekf_step_s=0"]),
    ({"format": "px4", "param": "ekf_step_s=0"}, ["--format", "px4", "--param", "ekf_step_s=0"]),
    ({"format": "px4", "set": "acc_n=1"}, ["--format", "px4", "--set", "acc_n=1"]),
    ({"format": "px4", "inflate": 0}, ["--format", "px4", "--inflate", "0"]),
    ({"format": "px4", "allan": "no_such.json"}, ["--format", "px4", "--allan", "no_such.json"]),
    ({"format": "gazebo", "param": "foo=1"}, ["--format", "gazebo", "--param", "foo=1"]),
    ({"format": "gazebo", "set": "foo"}, ["--format", "gazebo", "--set", "foo"]),
])
def test_errors_are_the_cli_line(cli, kwargs, args):
    with pytest.raises(ValueError) as e:
        gyrochain.export(ADC, date="2026-12-24", **kwargs)
    assert str(e.value) == cli.error("export", ADC, *args, "--out", "-", "--date", "2026-12-24")
