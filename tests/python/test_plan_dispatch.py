"""gyrocal.plan_check and gyrocal.simulate run the program's plan check and
simulation (pipeline/plan_check_files.h CheckPlanFiles, pipeline/
simulate_files.h ReadSimulation): the same reading of the plan and spec,
the same term settings and the same checks, for one gyro, a triad and an
IMU session. Each test is a check the program made and Python once skipped."""
import csv
import json
import os
import subprocess

import numpy as np
import pytest
import yaml

import gyrocal

SOURCE = os.environ["GYROCAL_SOURCE_DIR"]
BINARY = os.environ["GYROCAL_BINARY"]
PLAN = os.path.join(SOURCE, "testplans", "acceptance_campaign.yaml")
TRIAD_PLAN = os.path.join(SOURCE, "testplans", "triad_12_position.yaml")
OWN_LOG_PLAN = os.path.join(SOURCE, "testplans", "mems_triad_overnight.yaml")
GYRO_NOMINAL = os.path.join(SOURCE, "data", "specs", "mems_gyro_nominal.yaml")


def program(*args):
    return subprocess.run([BINARY, *args], capture_output=True, text=True)


def triad_spec(tmp_path):
    data, spec = tmp_path / "t.csv", tmp_path / "triad.yaml"
    r = program("simulate", "--spec", GYRO_NOMINAL, "--plan", TRIAD_PLAN, "--out", str(data), "--seed", "4")
    assert r.returncode == 0, r.stderr
    r = program("fit", "--plan", TRIAD_PLAN, "--data", str(data), "--out", str(spec))
    assert r.returncode == 0, r.stderr
    return str(spec)


def test_a_triads_plan_check_takes_the_plans_per_gyro_settings(tmp_path):
    """A triad's plan's fit.fix (x.KEY) reaches gyro x's check, as the
    program's: Python once checked every gyro with no setting at all."""
    plan = tmp_path / "triad.yaml"
    plan.write_text(open(TRIAD_PLAN).read() + "fit: {fix: [x.bias_deg_h=0]}\n")
    check = gyrocal.plan_check(str(plan), GYRO_NOMINAL)
    assert check["x"]["bias_deg_h"]["fixed"] and not check["y"]["bias_deg_h"]["fixed"]
    r = program("plan", "check", "--plan", str(plan), "--spec", GYRO_NOMINAL, "--format", "json")
    assert r.returncode == 0, r.stderr
    docs = json.loads(r.stdout)  # one document, a gyro's check under each axis
    assert list(docs) == ["x", "y", "z"]
    for axis in "xyz":
        for key, p in docs[axis]["parameters"].items():
            assert check[axis][key]["fixed"] == bool(p.get("fixed")), (axis, key)
            if "sigma" in p:
                assert check[axis][key]["sigma"] == pytest.approx(p["sigma"], rel=1e-12), (axis, key)


def test_pulse_output_without_the_plans_S0_names_the_plan():
    with pytest.raises(gyrocal.Error) as e:
        gyrocal.simulate(GYRO_NOMINAL, TRIAD_PLAN, output="pulses")
    assert e.value.file == TRIAD_PLAN
    r = program("simulate", "--spec", GYRO_NOMINAL, "--plan", TRIAD_PLAN, "--out", "/dev/null", "--output", "pulses")
    assert r.stderr.strip() == "gyrocal: " + str(e.value)


def test_a_triads_spec_for_one_gyros_plan_is_refused_as_the_program_refuses_it(tmp_path):
    spec = triad_spec(tmp_path)
    with pytest.raises(gyrocal.Error) as e:
        gyrocal.simulate(spec, PLAN)
    r = program("simulate", "--spec", spec, "--plan", PLAN, "--out", str(tmp_path / "x.csv"))
    assert r.returncode != 0
    assert r.stderr.strip() == "gyrocal: " + str(e.value)
    assert "it needs a triad's plan" in str(e.value)


def test_simulate_gives_one_log_of_the_plan_as_the_program_writes_it(tmp_path):
    """A plan whose station has its own log (data:): without a station the
    main log's stations, with one that station alone; each the program's."""
    for station in (None, "overnight"):
        run = gyrocal.simulate(GYRO_NOMINAL, OWN_LOG_PLAN, seed=2, **({"station": station} if station else {}))
        out = tmp_path / ("%s.csv" % station)
        args = ["simulate", "--spec", GYRO_NOMINAL, "--plan", OWN_LOG_PLAN, "--out", str(out), "--seed", "2"]
        r = program(*args + (["--station", station] if station else []))
        assert r.returncode == 0, r.stderr
        rows = [row for row in csv.reader(open(out)) if not row[0].startswith("#")]
        header, rows = rows[0], rows[1:]
        assert ("overnight" in run["station"]) == (station is not None)
        assert run["station"] == [row[1] for row in rows]
        for i, name in enumerate(header):
            if name != "station":
                assert np.array_equal(run[name], np.array([float(row[i]) for row in rows])), name


def test_simulate_gives_the_programs_notes_as_warnings(tmp_path):
    """Stations beyond the spec's full scale: the note `gyrocal simulate`
    prints on stderr is a Python warning, word for word; the dict stays one
    of arrays."""
    spec = os.path.join(SOURCE, "data", "specs", "all_terms_fog.yaml")
    plan = os.path.join(SOURCE, "testplans", "rate_table_scale_factor.yaml")
    with pytest.warns(UserWarning) as caught:
        run = gyrocal.simulate(spec, plan, seed=1)
    assert "notes" not in run
    r = program("simulate", "--spec", spec, "--plan", plan, "--out", str(tmp_path / "x.csv"), "--seed", "1")
    assert r.returncode == 0, r.stderr
    notes = [line for line in r.stderr.splitlines() if line.startswith("gyrocal: note: ")]
    assert [str(w.message) for w in caught] == notes
    assert "sf+400 (400 deg/s)" in notes[0]


def test_a_triads_spec_keeps_its_covariance_through_read_and_write(tmp_path):
    """read_spec then write_spec of a fitted triad: the covariance section,
    lost before (the reader dropped it), is written again with its numbers."""
    spec = triad_spec(tmp_path)
    again = str(tmp_path / "again.yaml")
    gyrocal.write_spec(gyrocal.read_spec(spec), again)
    first, second = yaml.safe_load(open(spec)), yaml.safe_load(open(again))
    assert "covariance" in first
    assert second["covariance"]["parameters"] == first["covariance"]["parameters"]
    assert np.allclose(second["covariance"]["matrix"], first["covariance"]["matrix"], rtol=1e-12, atol=0)
