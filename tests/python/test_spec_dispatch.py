"""gyrocal.compensate goes through the library's one dispatch on the spec's
sensor, as `gyrocal compensate` does: a plan gives the same checks (its
stations) and a plan of another sensor is refused the same way."""
import os
import subprocess

import pytest

import gyrocal

SOURCE = os.environ["GYROCAL_SOURCE_DIR"]
BINARY = os.environ["GYROCAL_BINARY"]
SPEC = os.path.join(SOURCE, "data", "specs", "table1_fog.yaml")
PLAN = os.path.join(SOURCE, "testplans", "six_position.yaml")
TRIAD_PLAN = os.path.join(SOURCE, "testplans", "mems_imu_acceptance.yaml")


def _program(*args):
    return subprocess.run([BINARY, *args], capture_output=True, text=True)


def test_a_station_the_plan_lacks_is_refused_by_both(tmp_path):
    data = tmp_path / "d.csv"
    data.write_text("time_s,station,rate_deg_h,temp_C\n0,nowhere,10,25\n0.05,nowhere,11,25\n")
    r = _program("compensate", "--spec", SPEC, "--data", str(data), "--plan", PLAN, "--out", str(tmp_path / "c.csv"))
    assert r.returncode == 2
    assert "d.csv:2: station 'nowhere' is not in the plan" in r.stderr
    # Before, Python took only the plan's specific force and compensated the rows.
    with pytest.raises(gyrocal.Error, match="station 'nowhere' is not in the plan"):
        gyrocal.compensate(SPEC, str(data), plan=PLAN)


def test_a_triads_plan_with_one_gyros_spec_is_refused_by_both(tmp_path):
    data = tmp_path / "d.csv"
    data.write_text("time_s,rate_deg_h\n0,10\n0.01,11\n")
    r = _program("compensate", "--spec", SPEC, "--data", str(data), "--plan", TRIAD_PLAN,
                 "--out", str(tmp_path / "c.csv"))
    assert r.returncode == 2
    assert "one gyro's spec needs one gyro's plan" in r.stderr
    assert not (tmp_path / "c.csv").exists()
    with pytest.raises(gyrocal.Error, match="one gyro's spec needs one gyro's plan"):
        gyrocal.compensate(SPEC, str(data), plan=TRIAD_PLAN)
