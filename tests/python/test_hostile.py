"""The module under hostile arguments: no call crashes the interpreter,
every argument is checked before any work (TypeError naming it, or
gyrocal.Error, which is a ValueError), errors name the user's own rows and
columns (never the module's temporary files), text cannot add rows to the
data, and no result holds NaN or inf where a number is due."""
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import gyrocal

SOURCE = os.environ["GYROCAL_SOURCE_DIR"]
PLAN = os.path.join(SOURCE, "testplans", "acceptance_campaign.yaml")
TRIAD_PLAN = os.path.join(SOURCE, "testplans", "mems_imu_acceptance.yaml")
IMU_PLAN = os.path.join(SOURCE, "testplans", "imu_free_rotation.yaml")
DATA = os.path.join(SOURCE, "data", "campaign", "table1_campaign.csv")
IMU_LOG = os.path.join(SOURCE, "data", "imu", "hand_session.csv")
SPEC = os.path.join(SOURCE, "data", "specs", "table1_fog.yaml")
LIMITS = os.path.join(SOURCE, "testplans", "limits_table1.yaml")
NOISE = np.random.default_rng(11).standard_normal(20_000)


def in_child(code):
    """Runs code in a fresh interpreter (a crash there is a failed test, not
    a dead suite); returns its exit code and output."""
    r = subprocess.run([sys.executable, "-c", "import gyrocal, numpy as np\n" + code], capture_output=True,
                       text=True, env=os.environ, timeout=120)
    return r.returncode, r.stdout + r.stderr


@pytest.fixture(scope="module")
def campaign():
    pd = pytest.importorskip("pandas")
    return pd.read_csv(DATA, comment="#")


def no_temporary_named(message):
    assert "gyrocal_" not in message and ".csv" not in message and ".json" not in message, message


# 1. The exception -------------------------------------------------------

def test_error_is_a_value_error_with_file_line_and_problem(tmp_path):
    assert issubclass(gyrocal.Error, ValueError)
    plan = tmp_path / "p.yaml"
    plan.write_text(open(PLAN).read().replace("sample_rate_hz: 20", "sample_rate_hz: twenty"))
    line = next(i + 1 for i, l in enumerate(open(plan)) if "twenty" in l)
    try:
        gyrocal.fit(str(plan), DATA)
    except ValueError as e:  # a notebook's except ValueError catches it
        assert isinstance(e, gyrocal.Error)
        assert e.file == str(plan) and e.line == line, (e.file, e.line)
        assert "twenty" in e.problem and str(e) == "%s:%d: %s" % (plan, line, e.problem)
    else:
        pytest.fail("no error")
    with pytest.raises(gyrocal.Error) as e:
        gyrocal.allan(NOISE, 0)
    assert e.value.file == "" and e.value.line == 0 and "sample_rate_hz" in e.value.problem


# 2. Every argument checked before any work ------------------------------

@pytest.mark.parametrize("plan, data", [(PLAN, "[]"), (PLAN, "()"), (TRIAD_PLAN, "[]"), (IMU_PLAN, "[]")])
def test_fit_without_data_is_refused_not_a_crash(plan, data):
    rc, out = in_child("try:\n gyrocal.fit(%r, %s)\nexcept gyrocal.Error as e:\n print('refused:', e)" % (plan, data))
    assert rc == 0, out
    assert "refused: data: no runs given" in out, out


def test_fit_arguments_of_the_wrong_type_name_the_argument(campaign):
    for data in (5, None, [5], 3.5, b"bytes"):
        with pytest.raises(TypeError, match=r"^data"):
            gyrocal.fit(PLAN, data)
    with pytest.raises(TypeError, match=r"^plan"):
        gyrocal.fit(5, DATA)
    with pytest.raises(TypeError, match=r"^plan"):
        gyrocal.fit(["a", "b"], DATA)
    with pytest.raises(TypeError, match=r"^nominal"):
        gyrocal.fit(PLAN, DATA, nominal=3.0)
    with pytest.raises(TypeError, match=r"^clip_outliers"):
        gyrocal.fit(PLAN, DATA, clip_outliers="5")
    with pytest.raises(TypeError, match=r"^exclude"):
        gyrocal.fit(PLAN, DATA, exclude=[1])
    with pytest.raises(TypeError, match=r"^all_terms"):
        gyrocal.fit(PLAN, DATA, all_terms="no")  # bool("no") is True: never guessed
    with pytest.raises(TypeError, match=r"^progress"):
        gyrocal.fit(PLAN, DATA, progress=5)
    for k in (0, -1, math.nan):  # the library's check, as the program's --clip-outliers
        with pytest.raises(gyrocal.Error, match="clip-outliers: K must be positive"):
            gyrocal.fit(PLAN, DATA, clip_outliers=k)


def test_one_exclusion_may_be_a_string():
    # A str is one exclusion, not its characters ('s', 'f', ...).
    with pytest.raises(gyrocal.Error, match="'nowhere'"):
        gyrocal.fit(PLAN, DATA, exclude="nowhere")


def test_other_calls_check_their_arguments():
    with pytest.raises(TypeError, match=r"^spec"):
        gyrocal.accept(5, LIMITS)
    with pytest.raises(TypeError, match=r"^limits"):
        gyrocal.accept(SPEC, [1, 2])
    with pytest.raises(TypeError, match=r"^spec"):
        gyrocal.plan_check(PLAN, 7)
    with pytest.raises(TypeError, match=r"^seed"):
        gyrocal.simulate(SPEC, PLAN, seed=1.5)
    with pytest.raises(gyrocal.Error, match=r"seed"):
        gyrocal.simulate(SPEC, PLAN, seed=-1)
    with pytest.raises(TypeError, match=r"^output"):
        gyrocal.simulate(SPEC, PLAN, output=3)
    with pytest.raises(TypeError, match=r"^data"):
        gyrocal.compensate(SPEC, 5)
    with pytest.raises(TypeError, match=r"^path"):
        gyrocal.write_spec(gyrocal.read_spec(SPEC), 5)
    with pytest.raises(TypeError, match=r"^path"):
        gyrocal.read_spec(None)
    with pytest.raises(gyrocal.Error, match=r"format"):
        gyrocal.write_spec(gyrocal.read_spec(SPEC), "x.yaml", format="xml")


def test_a_dict_with_numpy_numbers_is_taken_and_a_nan_in_it_named(tmp_path):
    spec = gyrocal.read_spec(SPEC)
    spec["T_ref_C"] = np.float64(spec["T_ref_C"])
    spec["parameters"]["eps_K_ppm"]["value"] = np.int64(2000)
    gyrocal.write_spec(spec, tmp_path / "s.yaml")
    assert gyrocal.read_spec(tmp_path / "s.yaml")["parameters"]["eps_K_ppm"]["value"] == 2000
    spec["parameters"]["eps_K_ppm"]["value"] = math.nan
    with pytest.raises(gyrocal.Error) as e:
        gyrocal.write_spec(spec, tmp_path / "t.yaml")
    assert str(e.value).startswith("spec (a dict): ") and "eps_K_ppm" in str(e.value)
    no_temporary_named(str(e.value))
    assert not (tmp_path / "t.yaml").exists()


@pytest.mark.parametrize("n", [0, 1, 2, 3, 4])
def test_allan_refuses_a_series_too_short_for_its_terms(n):
    with pytest.raises(gyrocal.Error, match="too few samples"):
        gyrocal.allan(NOISE[:n], 100.0)


@pytest.mark.parametrize("taus", [[-1.0], [0.0], [math.nan], [math.inf], [0.1, -1.0], []])
def test_allan_refuses_taus_the_program_refuses(taus):
    with pytest.raises(gyrocal.Error, match="taus"):
        gyrocal.allan(NOISE, 100.0, taus=taus)


@pytest.mark.parametrize("rate_hz", [math.inf, math.nan, 1e-300, -1.0, 0.0, 1e300])
def test_allan_refuses_a_sample_rate_without_a_finite_interval(rate_hz):
    with pytest.raises(gyrocal.Error, match="sample_rate_hz"):
        gyrocal.allan(NOISE, rate_hz)


def test_allan_arguments_of_the_wrong_type_name_the_argument():
    with pytest.raises(TypeError, match=r"^rate"):
        gyrocal.allan(["a", "b", "c"] * 100, 100.0)
    with pytest.raises(TypeError, match=r"^rate"):
        gyrocal.allan(None, 100.0)
    with pytest.raises(gyrocal.Error, match=r"^rate"):
        gyrocal.allan(np.zeros((100, 2)), 100.0)
    with pytest.raises(TypeError, match=r"^sample_rate_hz"):
        gyrocal.allan(NOISE, "100")
    with pytest.raises(TypeError, match=r"^taus"):
        gyrocal.allan(NOISE, 100.0, taus=5)
    with pytest.raises(TypeError, match=r"^taus"):
        gyrocal.allan(NOISE, 100.0, taus=["a"])
    with pytest.raises(TypeError, match=r"^unit"):
        gyrocal.allan(NOISE, 100.0, unit=None)
    with pytest.raises(TypeError, match=r"^threads"):
        gyrocal.allan(NOISE, 100.0, threads=2.5)
    for threads in (0, -3):
        with pytest.raises(gyrocal.Error, match=r"threads"):
            gyrocal.allan(NOISE, 100.0, threads=threads)
    for k in (0, -1, math.nan):
        with pytest.raises(gyrocal.Error, match="clip-outliers: K must be positive"):
            gyrocal.allan(NOISE, 100.0, clip_outliers=k)
    with pytest.raises(gyrocal.Error, match="tau-min: must be positive"):
        gyrocal.allan(NOISE, 100.0, tau_min_s=math.nan)


# 3. Errors name the user's rows and columns -----------------------------

def test_a_nan_in_a_dataframe_is_named_by_row_and_column(campaign):
    frame = campaign.copy()
    frame.loc[17, "rate_deg_h"] = math.nan
    with pytest.raises(gyrocal.Error) as e:
        gyrocal.fit(PLAN, frame)
    assert str(e.value).startswith("data: row 17, column rate_deg_h: "), str(e.value)
    no_temporary_named(str(e.value))
    # The second run of a list is named as such.
    with pytest.raises(gyrocal.Error, match=r"^data\[1\]: row 17, column rate_deg_h: "):
        gyrocal.fit(PLAN, [campaign, frame])
    with pytest.raises(gyrocal.Error, match=r"^data: row 17, column rate_deg_h: "):
        gyrocal.compensate(SPEC, frame)


def test_time_going_back_in_a_dataframe_is_named_by_row(campaign):
    frame = campaign.copy()
    frame.loc[40, "time_s"] = 0.0
    with pytest.raises(gyrocal.Error) as e:
        gyrocal.fit(PLAN, frame)
    assert str(e.value).startswith("data: row 40: time_s 0 is not after the previous row's "), str(e.value)
    no_temporary_named(str(e.value))


def test_a_dict_of_arrays_missing_a_column_names_no_temporary_file(campaign):
    arrays = {"time_s": campaign.time_s.to_numpy(), "station": campaign.station.to_numpy().astype(str)}
    with pytest.raises(gyrocal.Error) as e:
        gyrocal.fit(PLAN, arrays)
    assert str(e.value).startswith("data: "), str(e.value)
    no_temporary_named(str(e.value))


def test_an_imu_dataframe_with_a_nan_is_named_by_row_and_column():
    pd = pytest.importorskip("pandas")
    log = pd.read_csv(IMU_LOG)
    log["rate_y_counts"] = log["rate_y_counts"].astype(float)
    log.loc[5, "rate_y_counts"] = math.nan
    with pytest.raises(gyrocal.Error) as e:
        gyrocal.fit(IMU_PLAN, log)
    assert str(e.value).startswith("data: row 5, column rate_y_counts: "), str(e.value)
    no_temporary_named(str(e.value))


def test_a_plan_dict_error_names_the_argument_not_a_temporary_file():
    plan = {"gyrocal_plan": 1, "name": "x", "sample_rate_hz": 20, "T_ref_C": 25, "stations": [],
            "statons": []}
    with pytest.raises(gyrocal.Error) as e:
        gyrocal.fit(plan, DATA)
    assert str(e.value).startswith("plan (a dict): "), str(e.value)
    assert "statons" in str(e.value)
    no_temporary_named(str(e.value))


# 4. Text cannot add rows -------------------------------------------------

@pytest.mark.parametrize("bad", ["sf+1\n999,sf+1,3600,25", "sf+1,extra", 'sf"1', "sf+1\r"])
def test_text_with_a_separator_is_refused_by_row_and_column(campaign, bad):
    frame = campaign.copy()
    frame["station"] = frame["station"].astype(object)
    frame.loc[123, "station"] = bad
    with pytest.raises(gyrocal.Error) as e:
        gyrocal.fit(PLAN, frame)
    assert str(e.value).startswith("data: row 123, column station: "), str(e.value)
    no_temporary_named(str(e.value))


def test_a_column_name_with_a_separator_is_refused(campaign):
    frame = campaign.rename(columns={"temp_C": "temp,C"})
    with pytest.raises(gyrocal.Error, match=r"^data: column 'temp,C'"):
        gyrocal.fit(PLAN, frame)


def test_a_first_column_the_reader_would_skip_is_refused(campaign):
    # A row starting with '#' is a comment to the reader: the row would vanish.
    frame = campaign[["station", "time_s", "rate_deg_h", "temp_C"]].copy()
    frame["station"] = frame["station"].astype(object)
    frame.loc[9, "station"] = "#sf+1"
    with pytest.raises(gyrocal.Error, match=r"^data: row 9, column station: "):
        gyrocal.fit(PLAN, frame)


# 5. No NaN where a number is due -----------------------------------------

def test_an_imu_fit_with_swapped_gyro_columns_raises():
    # In a child: the library's IMU fit is what is under test here, and a
    # crash in it must fail this test, not end the suite.
    rc, out = in_child("""
import math, pandas as pd
log = pd.read_csv(%r)
log = log.rename(columns={"rate_x_counts": "rate_y_counts", "rate_y_counts": "rate_x_counts"})
try:
    spec = gyrocal.fit(%r, log)
except gyrocal.Error as e:
    print("refused:", e)
else:
    print("spec:", spec["axes"]["x"]["parameters"]["eps_K_ppm"])
""" % (IMU_LOG, IMU_PLAN))
    assert rc == 0, out
    assert "refused: data: " in out and "swapped" in out, out
    no_temporary_named(out)


def _numbers(tree, where=""):
    if isinstance(tree, dict):
        for k, v in tree.items():
            yield from _numbers(v, where + "." + str(k))
    elif isinstance(tree, list):
        for i, v in enumerate(tree):
            yield from _numbers(v, "%s[%d]" % (where, i))
    elif isinstance(tree, float) or (tree is None and where.endswith((".value", ".sigma"))):
        yield where, tree


def test_results_hold_numbers_where_numbers_are_due():
    a = gyrocal.allan(NOISE, 100.0)
    for name in ("tau_s", "adev", "adev_lo", "adev_hi", "edf", "clusters"):
        assert np.isfinite(getattr(a, name)).all(), name
    rows = gyrocal.accept(SPEC, LIMITS)
    assert not [p for p in _numbers(rows) if p[1] is not None and not math.isfinite(p[1])]
    check = gyrocal.plan_check(PLAN, SPEC)
    assert not [p for p in _numbers(check) if p[1] is not None and not math.isfinite(p[1])]


def test_write_spec_never_writes_over_the_spec_it_reads(tmp_path):
    own = tmp_path / "s.yaml"
    own.write_bytes(open(SPEC, "rb").read())
    before = own.read_bytes()
    with pytest.raises(gyrocal.Error) as e:
        gyrocal.write_spec(str(own), own)
    assert "path" in str(e.value) and "spec" in str(e.value), str(e.value)
    assert own.read_bytes() == before


@pytest.mark.parametrize("call", [
    lambda p: gyrocal.read_spec(p),
    lambda p: gyrocal.accept(p, LIMITS),
    lambda p: gyrocal.plan_design(p, LIMITS, 1.0),
    lambda p: gyrocal.fit(PLAN, [p]),
])
def test_a_path_with_a_nul_is_refused_naming_it_not_cut_at_the_nul(call, tmp_path):
    # The file system would read "SPEC\0x" as SPEC, a file the user did not name.
    with pytest.raises(gyrocal.Error, match="holds a NUL character"):
        call(SPEC + "\0.bak")


def test_a_triads_limit_against_a_single_gyros_spec_raises_naming_the_line(tmp_path):
    limits = tmp_path / "triad_limits.yaml"
    limits.write_text("gyrocal_limits: 1\nlimits:\n  eps_K_ppm: {max_abs: 500}\n  all.N_deg_rt_h: {max: 0.01}\n"
                      "decision: {coverage_k: 2, rule: iso14253}\n")
    with pytest.raises(gyrocal.Error, match=r"triad_limits.yaml:4.*names a triad's quantity.*N_deg_rt_h"):
        gyrocal.accept(SPEC, str(limits))
