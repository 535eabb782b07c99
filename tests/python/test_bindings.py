"""The Python bindings against the program: the same numbers on the same
data, specs as dicts that round-trip, errors raised, a DataFrame taken, and
a contiguous array read in place."""
import os
import resource
import subprocess
import tempfile

import numpy as np
import pytest

import gyrocal

SOURCE = os.environ["GYROCAL_SOURCE_DIR"]
BINARY = os.environ["GYROCAL_BINARY"]
PLAN = os.path.join(SOURCE, "testplans", "acceptance_campaign.yaml")
DATA = os.path.join(SOURCE, "data", "campaign", "table1_campaign.csv")
SPEC = os.path.join(SOURCE, "data", "specs", "table1_fog.yaml")
LIMITS = os.path.join(SOURCE, "testplans", "limits_table1.yaml")


def run(*args):
    return subprocess.run([BINARY, *args], capture_output=True, text=True)


def table(path):
    rows = [l.rstrip("\n").split(",") for l in open(path) if not l.startswith("#")]
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]])


def table_with_text(path):
    rows = [l.rstrip("\n").split(",") for l in open(path) if not l.startswith("#")]
    return rows[0], rows[1:]


def test_allan_equals_the_program_exactly(tmp_path):
    rng = np.random.default_rng(5)
    rate = 3.0 + 0.8 * rng.standard_normal(300000) + np.cumsum(rng.standard_normal(300000)) * 1e-3
    csv = tmp_path / "rate.csv"
    with open(csv, "w") as f:
        f.write("time_s,rate_deg_h\n")
        for i, x in enumerate(rate):
            f.write("%r,%r\n" % (i * 0.01, float(x)))
    r = run("allan", "--data", str(csv), "--out", str(tmp_path / "a.csv"))
    assert r.returncode == 0, r.stderr
    header, t = table(tmp_path / "a.csv")
    a = gyrocal.allan(rate, 100.0)
    assert header[:5] == ["tau_s", "adev_deg_h", "adev_lo_deg_h", "adev_hi_deg_h", "clusters"]
    assert np.array_equal(a.tau_s, t[:, 0])
    assert np.array_equal(a.adev, t[:, 1])
    assert np.array_equal(a.adev_lo, t[:, 2])
    assert np.array_equal(a.adev_hi, t[:, 3])
    assert np.array_equal(a.clusters, t[:, 4])
    assert "sigma" in a.terms["N_deg_rt_h"]
    assert a.check["missed"] == 0


def test_allan_reads_a_contiguous_array_in_place():
    # 1e8 samples (800 MB): the array is read where it lies. The analysis
    # holds one buffer of its size, the phase (every phase point is needed at
    # lags up to half the record), and no copy of the input besides.
    n = 100_000_000
    rate = np.random.default_rng(1).standard_normal(n)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    a = gyrocal.allan(rate, 100.0)
    grown = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024 - before
    # Above 0.9: the peak measure does see the buffer (else it proves nothing).
    assert 0.9 * rate.nbytes < grown < 1.1 * rate.nbytes, grown / rate.nbytes
    assert rate[0] == np.random.default_rng(1).standard_normal(1)[0]  # the input untouched
    assert len(a.tau_s) == 26


def test_allan_outliers_are_found_and_clipped():
    rate = np.random.default_rng(2).standard_normal(100000)
    rate[5000:5050:5] += 200.0
    a = gyrocal.allan(rate, 100.0)
    assert a.outliers == 10
    assert any("10 samples lie beyond 10 robust sigmas" in w for w in a.warnings)
    c = gyrocal.allan(rate, 100.0, clip_outliers=8)
    assert c.adev[0] < a.adev[0]
    assert any("10 outlier samples clipped" in n for n in c.notes)


def test_fit_from_a_dataframe_equals_the_program(tmp_path):
    pd = pytest.importorskip("pandas")
    out = tmp_path / "fit.json"
    r = run("fit", "--plan", PLAN, "--data", DATA, "--out", str(out), "--format", "json")
    assert r.returncode == 0, r.stderr
    cli = gyrocal.read_spec(out)
    spec = gyrocal.fit(PLAN, pd.read_csv(DATA, comment="#"))
    for key, p in cli["parameters"].items():
        if "sigma" in p and "value" in p:
            assert spec["parameters"][key]["value"] == pytest.approx(p["value"], rel=1e-9, abs=1e-12), key
            assert spec["parameters"][key]["sigma"] == pytest.approx(p["sigma"], rel=1e-9), key
    assert spec["noise"]["N_deg_rt_h"]["value"] == pytest.approx(cli["noise"]["N_deg_rt_h"]["value"], rel=1e-12)
    # A dict of numpy arrays (the station as an array of str) gives the same spec.
    frame = pd.read_csv(DATA, comment="#")
    arrays = {c: frame[c].to_numpy() for c in frame.columns}
    arrays["station"] = arrays["station"].astype(str)
    again = gyrocal.fit(PLAN, arrays)
    assert again["parameters"] == spec["parameters"] and again["noise"] == spec["noise"]
    with pytest.raises(gyrocal.Error, match="has 3 rows"):
        gyrocal.fit(PLAN, {"time_s": np.arange(5.0), "rate_deg_h": np.zeros(3)})
    rows = gyrocal.accept(spec, LIMITS)
    assert rows[-1] == {"key": "overall", "verdict": "INCONCLUSIVE"}
    assert {r["key"] for r in rows[:-1]} >= {"bias_deg_h", "eps_K_ppm", "N_deg_rt_h"}


def test_specs_round_trip_as_dicts(tmp_path):
    spec = gyrocal.read_spec(SPEC)
    assert spec["parameters"]["eps_K_ppm"]["value"] == 2000.0
    gyrocal.write_spec(spec, tmp_path / "s.yaml")
    assert gyrocal.read_spec(tmp_path / "s.yaml") == spec
    gyrocal.write_spec(spec, tmp_path / "s.json")
    assert gyrocal.read_spec(tmp_path / "s.json") == spec


def test_errors_raise_with_the_programs_message(tmp_path):
    with pytest.raises(gyrocal.Error, match="cannot open"):
        gyrocal.fit(str(tmp_path / "none.yaml"), DATA)
    with pytest.raises(gyrocal.Error, match="newer than this gyrocal reads"):
        gyrocal.write_spec({"gyrocal_spec": 9}, tmp_path / "bad.yaml")
    assert not (tmp_path / "bad.yaml").exists()
    with pytest.raises(gyrocal.Error, match="sample_rate_hz"):
        gyrocal.allan(np.zeros(10), 0)
    # A gap a logger wrote as NaN, or an overflowed count: named, not a NaN table.
    rate = np.random.default_rng(3).standard_normal(50_000)
    rate[1234] = np.nan
    with pytest.raises(gyrocal.Error, match=r"sample 1234 \(t = 12.34 s\) is not a finite number"):
        gyrocal.allan(rate, 100.0)
    rate[1234] = -np.inf
    with pytest.raises(gyrocal.Error, match="sample 1234 .* not a finite number"):
        gyrocal.allan(rate, 100.0, clip_outliers=5)


def test_simulate_plan_check_and_compensate_in_memory():
    sim = gyrocal.simulate(SPEC, os.path.join(SOURCE, "testplans", "static_drift.yaml"), seed=3)
    assert set(sim) >= {"time_s", "station", "rate_deg_h", "temp_C"}
    assert len(sim["time_s"]) == len(sim["rate_deg_h"]) > 1000
    check = gyrocal.plan_check(PLAN, SPEC)
    assert check["eps_K_ppm"]["sigma"] == pytest.approx(2.558, rel=1e-3)
    comp = gyrocal.compensate(SPEC, DATA)
    assert len(comp["time_s"]) > 1000
    # The program's file, value for value.
    out = os.path.join(tempfile.mkdtemp(), "c.csv")
    r = run("compensate", "--spec", SPEC, "--data", DATA, "--out", out)
    assert r.returncode == 0, r.stderr
    header, t = table_with_text(out)
    assert list(comp) == header
    for i, h in enumerate(header):
        if h == "station":
            assert comp[h] == [row[i] for row in t]
        else:
            assert np.array_equal(comp[h], np.array([float(row[i]) for row in t])), h


def test_a_triad_fits_compensates_and_accepts_as_the_program_does(tmp_path):
    """A triad's plan: the fit gives the triad's spec, the same as the
    program's; plan check names the gyros' keys in the triad's names;
    compensation with the plan returns rates in unit axes; accept judges the
    triad's limits."""
    plan = os.path.join(SOURCE, "testplans", "triad_12_position.yaml")
    nominal = os.path.join(SOURCE, "data", "specs", "mems_gyro_nominal.yaml")
    run = gyrocal.simulate(nominal, plan, seed=4)
    assert set(["rate_x_deg_h", "rate_y_deg_h", "rate_z_deg_h"]) <= set(run)
    data = tmp_path / "t.csv"
    subprocess.run([BINARY, "simulate", "--spec", nominal, "--plan", plan, "--out", str(data), "--seed", "4"],
                   check=True, capture_output=True)
    spec = gyrocal.fit(plan, str(data))
    assert spec["sensor"] == "triad"
    assert "g_X_deg_h_per_g" in spec["axes"]["x"]["parameters"]
    subprocess.run([BINARY, "fit", "--plan", plan, "--data", str(data), "--out", str(tmp_path / "cli.yaml")],
                   check=True, capture_output=True)
    cli = gyrocal.read_spec(tmp_path / "cli.yaml")
    for axis in "xyz":
        assert spec["axes"][axis]["parameters"]["bias_deg_h"] == cli["axes"][axis]["parameters"]["bias_deg_h"]
    check = gyrocal.plan_check(plan, nominal)
    assert check["x"]["eps_K_ppm"]["undetermined"] and not check["x"]["bias_deg_h"]["undetermined"]
    comp = gyrocal.compensate(str(tmp_path / "cli.yaml"), str(data), plan=plan)
    assert len(comp["rate_z_deg_h"]) == len(run["time_s"])
    rows = gyrocal.accept(str(tmp_path / "cli.yaml"), os.path.join(SOURCE, "testplans", "limits_mems_imu.yaml"))
    assert any(r["key"] == "inter_axis_angle_xy_deg" for r in rows)


def test_an_imu_without_a_table_fits_from_a_dataframe_as_the_program_does(tmp_path):
    """An IMU session (sensor: imu) from a pandas DataFrame: the same spec as
    the program's on the file, with the accelerometers; compensation gives
    gravity at rest."""
    pandas = pytest.importorskip("pandas")
    plan = os.path.join(SOURCE, "testplans", "imu_free_rotation.yaml")
    log = os.path.join(SOURCE, "data", "imu", "hand_session.csv")
    spec = gyrocal.fit(plan, pandas.read_csv(log))
    subprocess.run([BINARY, "fit", "--plan", plan, "--data", log, "--out", str(tmp_path / "cli.yaml")],
                   check=True, capture_output=True)
    cli = gyrocal.read_spec(tmp_path / "cli.yaml")
    for axis in "xyz":
        assert spec["axes"][axis]["parameters"]["eps_K_ppm"] == cli["axes"][axis]["parameters"]["eps_K_ppm"]
        assert (spec["accelerometer"]["axes"][axis]["parameters"]["scale_factor"]
                == cli["accelerometer"]["axes"][axis]["parameters"]["scale_factor"])
    assert len(spec["imu_session"]["poses"]) == 36
    comp = gyrocal.compensate(str(tmp_path / "cli.yaml"), log)
    still = slice(0, 2000)
    g = np.sqrt(comp["acc_x_m_s2"][still] ** 2 + comp["acc_y_m_s2"][still] ** 2 + comp["acc_z_m_s2"][still] ** 2)
    assert abs(g.mean() - 9.80739) < 0.003


def test_long_work_reports_progress_and_ctrl_c_stops_it():
    """A progress callback hears of each stage, its fractions rising to 1;
    SIGINT during the work raises KeyboardInterrupt well before it would end,
    and the module works again afterwards."""
    import signal
    import threading
    import time

    heard = []
    gyrocal.fit(PLAN, DATA, progress=lambda stage, f: heard.append((stage, f)))
    stages = [s for s, _ in heard]
    assert any(s.startswith("reading ") for s in stages) and "allan" in stages and "fit" in stages
    fit_fractions = [f for s, f in heard if s == "fit"]
    assert fit_fractions == sorted(fit_fractions) and fit_fractions[-1] == 1.0
    rate = np.random.default_rng(8).standard_normal(2_000_000)
    seen = []
    gyrocal.allan(rate, 100.0, progress=lambda stage, f: seen.append(f))
    assert seen[-1] == 1.0

    plan = os.path.join(SOURCE, "bench", "plans", "static_1e7.yaml")
    start = time.monotonic()
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        gyrocal.simulate(SPEC, plan, seed=1)
    stopped = time.monotonic() - start
    timer.join()
    # The whole run takes about 6 s here: stopped at the next report after
    # the signal, not at the end.
    assert stopped < 1.5, stopped
    assert len(gyrocal.allan(rate[:100000], 100.0).tau_s) > 10  # usable again


def test_an_imu_plan_check_gives_the_programs_numbers():
    plan = os.path.join(SOURCE, "testplans", "imu_free_rotation.yaml")
    nominal = os.path.join(SOURCE, "data", "specs", "mems_gyro_nominal.yaml")
    check = gyrocal.plan_check(plan, nominal)
    r = run("plan", "check", "--plan", plan, "--spec", nominal)
    assert r.returncode == 0, r.stderr
    row = next(l for l in r.stdout.splitlines() if l.startswith("gyro eps_K, ppm"))
    printed = [float(x) for x in row.split()[-3:]]
    for axis, value in zip("xyz", printed):
        assert float("%.3g" % check["at_plan"]["gyro_eps_K_ppm"][axis]) == value
    assert [e["poses"] for e in check["by_poses"]] == [12, 24, 48]
    assert check["at_plan"]["poses"] == 36 and check["at_plan"]["refused"] == 0
