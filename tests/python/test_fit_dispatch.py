"""gyrocal.fit runs the program's fit (pipeline/fit_files.h FitFiles): the
same reading of the plan, nominal and own logs, the same term settings and
the same checks, for one gyro, a triad and an IMU session. Each test is a
check the program made and Python once skipped."""
import os
import subprocess

import pytest

import gyrocal

SOURCE = os.environ["GYROCAL_SOURCE_DIR"]
BINARY = os.environ["GYROCAL_BINARY"]
PLAN = os.path.join(SOURCE, "testplans", "acceptance_campaign.yaml")
DATA = os.path.join(SOURCE, "data", "campaign", "table1_campaign.csv")
NOMINAL = os.path.join(SOURCE, "data", "specs", "table1_fog.yaml")
TRIAD_PLAN = os.path.join(SOURCE, "testplans", "triad_12_position.yaml")
GYRO_NOMINAL = os.path.join(SOURCE, "data", "specs", "mems_gyro_nominal.yaml")
IMU_PLAN = os.path.join(SOURCE, "testplans", "imu_free_rotation.yaml")
IMU_LOG = os.path.join(SOURCE, "data", "imu", "hand_session.csv")


def at_another_T_ref(path, tmp_path):
    text = open(path).read()
    assert "T_ref_C: 25" in text
    out = tmp_path / ("other_T_ref_" + os.path.basename(path))
    out.write_text(text.replace("T_ref_C: 25", "T_ref_C: 30"))
    return str(out)


def program(*args):
    return subprocess.run([BINARY, *args], capture_output=True, text=True)


def simulated_triad(tmp_path, plan, name="t.csv"):
    data = tmp_path / name
    r = program("simulate", "--spec", GYRO_NOMINAL, "--plan", plan, "--out", str(data), "--seed", "4")
    assert r.returncode == 0, r.stderr
    return str(data)


def test_a_nominal_at_another_T_ref_is_refused_as_the_program_refuses_it(tmp_path):
    nominal = at_another_T_ref(NOMINAL, tmp_path)
    with pytest.raises(gyrocal.Error) as e:
        gyrocal.fit(PLAN, DATA, nominal=nominal)
    assert e.value.file == nominal
    assert "T_ref_C 30 differs from the plan's 25" in e.value.problem, str(e.value)
    r = program("fit", "--plan", PLAN, "--data", DATA, "--nominal", nominal, "--out", str(tmp_path / "s.yaml"))
    assert r.returncode == 2 and e.value.problem in r.stderr, r.stderr


def test_a_triads_nominal_at_another_T_ref_is_refused_as_the_program_refuses_it(tmp_path):
    data = simulated_triad(tmp_path, TRIAD_PLAN)
    nominal = at_another_T_ref(GYRO_NOMINAL, tmp_path)
    with pytest.raises(gyrocal.Error) as e:
        gyrocal.fit(TRIAD_PLAN, data, nominal=nominal)
    assert e.value.file == nominal
    assert "T_ref_C 30 differs from the plan's 25" in e.value.problem, str(e.value)
    r = program("fit", "--plan", TRIAD_PLAN, "--data", data, "--nominal", nominal, "--out", str(tmp_path / "s.yaml"))
    assert r.returncode == 2 and e.value.problem in r.stderr, r.stderr


def test_a_triad_plans_terms_of_one_gyro_hold_in_python_as_in_the_program(tmp_path):
    plan = tmp_path / "plan.yaml"
    plan.write_text(open(TRIAD_PLAN).read() + "fit: {fix: [y.bias_deg_h=-150], free: [z.g_Y_deg_h_per_g]}\n")
    data = simulated_triad(tmp_path, str(plan))
    spec = gyrocal.fit(str(plan), data)
    held = spec["axes"]["y"]["parameters"]["bias_deg_h"]
    assert held.get("fixed") and held["value"] == -150.0, held
    assert not spec["axes"]["x"]["parameters"]["bias_deg_h"].get("fixed")
    r = program("fit", "--plan", str(plan), "--data", data, "--out", str(tmp_path / "cli.yaml"))
    assert r.returncode == 0, r.stderr
    cli = gyrocal.read_spec(str(tmp_path / "cli.yaml"))
    for axis in "xyz":
        assert spec["axes"][axis]["parameters"] == cli["axes"][axis]["parameters"], axis


def test_a_stations_own_log_given_as_data_feeds_that_station_as_in_the_program(tmp_path):
    """The plan's folder lacks the station's own log (data: overnight.csv);
    given among the data it is that station's log, not a run of the plan."""
    (tmp_path / "plan").mkdir()
    plan = tmp_path / "plan" / "plan.yaml"
    text = open(os.path.join(SOURCE, "testplans", "mems_triad_overnight.yaml")).read()
    assert "duration_s: 36000" in text
    plan.write_text(text.replace("duration_s: 36000", "duration_s: 1800"))
    main, night = str(tmp_path / "main.csv"), str(tmp_path / "overnight.csv")
    assert program("simulate", "--spec", GYRO_NOMINAL, "--plan", str(plan), "--out", main, "--seed", "3").returncode == 0
    r = program("simulate", "--spec", GYRO_NOMINAL, "--plan", str(plan), "--station", "overnight", "--out", night,
                "--seed", "4")
    assert r.returncode == 0, r.stderr
    spec = gyrocal.fit(str(plan), [main, night])
    files = spec["provenance"]["data"]
    assert [f.get("station", "") for f in files] == ["", "overnight"], files
    assert program("fit", "--plan", str(plan), "--data", main, "--data", night, "--out",
                   str(tmp_path / "cli.yaml")).returncode == 0
    cli = gyrocal.read_spec(str(tmp_path / "cli.yaml"))
    for axis in "xyz":
        assert spec["axes"][axis]["parameters"] == cli["axes"][axis]["parameters"], axis
        assert spec["axes"][axis]["noise"] == cli["axes"][axis]["noise"], axis


def test_an_imu_session_of_two_logs_is_refused_in_the_programs_words(tmp_path):
    with pytest.raises(gyrocal.Error) as e:
        gyrocal.fit(IMU_PLAN, [IMU_LOG, IMU_LOG])
    assert "data: an IMU session is one log; 2 were given (fit each session on its own)" in str(e.value)
    r = program("fit", "--plan", IMU_PLAN, "--data", IMU_LOG, "--data", IMU_LOG, "--out", str(tmp_path / "s.yaml"))
    assert r.returncode == 2 and "--data: an IMU session is one log; 2 were given" in r.stderr, r.stderr
