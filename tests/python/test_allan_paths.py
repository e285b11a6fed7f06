# gyrochain.allan on a path with no file, or a directory: the CLI's one line naming the path and
# the fix (it used to ask for --column, as for a CSV record that is not an IMU log).
import pytest

import gyrochain


@pytest.mark.parametrize("kind", ["missing", "directory"])
def test_allan_names_a_bad_path(cli, tmp_path, kind):
    path = str(tmp_path / "nofile.csv") if kind == "missing" else str(tmp_path)
    msg = cli.error("allan", path)
    what = "no such file" if kind == "missing" else "is a directory, not a file"
    assert msg == "%s: %s; give the path of the record (a CSV file, or an EuRoC or Kalibr IMU log)" % (path, what), msg
    with pytest.raises(ValueError) as e:
        gyrochain.allan(path)
    assert str(e.value) == msg
