"""The thermal lag in the Python module as the program gives it: measured
from temp_C and temp_chamber_C, thermal_lag_s in the fit's spec with the
program's value and sigma to the last digit, and not determined (with the
program's bound) where the lag does not show; gyrocal.simulate gives the
chamber's column of a plan that logs it. A short chamber run, so each test
takes well under a second."""
import json
import os
import subprocess

import pytest

import gyrocal

SOURCE = os.environ["GYROCAL_SOURCE_DIR"]
BINARY = os.environ["GYROCAL_BINARY"]
TRUTH = os.path.join(SOURCE, "data", "specs", "nav_fog_lag.yaml")

MOUNT = "mount: {IRA: up, IRX: east}"
# Soaks at 0, 15 and 30 degC with 1 degC/min ramps between (IRA up, so the
# misalignment is fixed at 0 in the plan).
PLAN = "\n".join([
    "gyrocal_plan: 1", "name: short chamber run", "site: {latitude_deg: 48.1}", "sample_rate_hz: 10",
    "T_ref_C: 25", "settle_s: 5", "grade: navigation",
    "temperature: {source: sensor, log_chamber: true, noise_C: 0.01}",
    "fit: {fix: [theta_x_mrad=0, theta_y_mrad=0]}", "stations:",
    "  - {id: p00-dwell, %s, temp_C: 0, duration_s: 300}" % MOUNT,
    "  - {id: p00+100, %s, temp_C: 0, table_rate_deg_s: 100, duration_s: 60}" % MOUNT,
    "  - {id: p00-100, %s, temp_C: 0, table_rate_deg_s: -100, duration_s: 60}" % MOUNT,
    "  - {id: ramp-p00, %s, temp_C: 0, temp_ramp_C_per_min: 1, duration_s: 900}" % MOUNT,
    "  - {id: p15-dwell, %s, temp_C: 15, duration_s: 300}" % MOUNT,
    "  - {id: p15+100, %s, temp_C: 15, table_rate_deg_s: 100, duration_s: 60}" % MOUNT,
    "  - {id: p15-100, %s, temp_C: 15, table_rate_deg_s: -100, duration_s: 60}" % MOUNT,
    "  - {id: ramp-p15, %s, temp_C: 15, temp_ramp_C_per_min: 1, duration_s: 900}" % MOUNT,
    "  - {id: p30-dwell, %s, temp_C: 30, duration_s: 300}" % MOUNT,
    "  - {id: p30+100, %s, temp_C: 30, table_rate_deg_s: 100, duration_s: 60}" % MOUNT,
    "  - {id: p30-100, %s, temp_C: 30, table_rate_deg_s: -100, duration_s: 60}" % MOUNT, ""])


def run(*args):
    r = subprocess.run([BINARY, *args], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r


def truth_with_lag(tmp_path, lag):
    text = open(TRUTH).read().replace("thermal_lag_s:             {value: 480}",
                                      "" if lag is None else "thermal_lag_s: {value: %s}" % lag)
    path = tmp_path / "truth.yaml"
    path.write_text(text)
    return str(path)


def simulated(tmp_path, lag):
    plan = tmp_path / "plan.yaml"
    plan.write_text(PLAN)
    data = tmp_path / "data.csv"
    run("simulate", "--spec", truth_with_lag(tmp_path, lag), "--plan", str(plan), "--out", str(data), "--seed", "4805")
    return str(plan), str(data)


def program_fit(tmp_path, plan, data):
    out = tmp_path / "cli.json"
    run("fit", "--plan", plan, "--data", data, "--out", str(out), "--format", "json")
    return json.loads(out.read_text())


def test_a_small_lag_has_the_programs_value_and_sigma(tmp_path):
    plan, data = simulated(tmp_path, 30)
    cli = program_fit(tmp_path, plan, data)["parameters"]["thermal_lag_s"]
    spec = gyrocal.fit(plan, data)
    assert spec["parameters"]["thermal_lag_s"] == cli
    lag = spec["parameters"]["thermal_lag_s"]
    assert abs(lag["value"] - 30.0) < 2 * lag["sigma"]
    assert 0.004 < lag["sigma"] < 0.05
    # A DataFrame read back exactly gives the same to the last digit.
    pd = pytest.importorskip("pandas")
    frame = pd.read_csv(data, comment="#", float_precision="round_trip")
    assert gyrocal.fit(plan, frame)["parameters"]["thermal_lag_s"] == cli


def test_a_lag_that_does_not_show_is_not_determined_with_the_programs_bound(tmp_path):
    plan, data = simulated(tmp_path, None)
    cli = program_fit(tmp_path, plan, data)["parameters"]["thermal_lag_s"]
    lag = gyrocal.fit(plan, data)["parameters"]["thermal_lag_s"]
    assert lag == cli
    assert lag["undetermined"] is True
    assert "value" not in lag and "sigma" not in lag
    assert 0 < lag["upper_bound"] < lag["upper_bound_k2"] < 0.045


def test_simulate_gives_the_chambers_column_and_the_fit_measures_the_lag(tmp_path):
    plan = tmp_path / "plan.yaml"
    plan.write_text(PLAN)
    data = gyrocal.simulate(truth_with_lag(tmp_path, 30), str(plan), seed=4805)
    assert list(data) == ["time_s", "station", "rate_deg_h", "temp_C", "temp_chamber_C"]
    lag = gyrocal.fit(str(plan), data)["parameters"]["thermal_lag_s"]
    assert abs(lag["value"] - 30.0) < 2 * lag["sigma"]
