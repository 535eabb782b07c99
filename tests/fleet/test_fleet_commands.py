"""gyrocal fleet add|list|history|lot end to end on simulated lots: units
simulated with a known spread (gyrocal simulate) and fitted (gyrocal fit),
the lot's statistics against the same formulas computed here from the spec
files, the registry's transactions under concurrent writers and kill -9."""
import json
import math
import os
import re
import signal
import sqlite3
import stat
import subprocess
import time

import pytest
import yaml

SOURCE = os.environ["GYROCAL_SOURCE_DIR"]
BINARY = os.environ["GYROCAL_BINARY"]
PLAN = os.path.join(SOURCE, "testplans", "rate_table_scale_factor.yaml")
NOMINAL = os.path.join(SOURCE, "data", "specs", "table1_fog.yaml")
Z = [-1.5, -0.8, -0.3, 0.0, 0.2, 0.6, 1.1, 1.4]  # the units' offsets, in spreads
BIAS_SPREAD_DEG_H, EPS_K_SPREAD_PPM = 1.5, 40.0


def run(*args, check=True):
    r = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True)
    if check:
        assert r.returncode == 0, r.stderr
    return r


def simulate_unit(folder, serial, bias_deg_h, eps_k_ppm, seed, test_date):
    spec = yaml.safe_load(open(NOMINAL))
    spec["parameters"]["bias_deg_h"]["value"] = bias_deg_h
    spec["parameters"]["eps_K_ppm"]["value"] = eps_k_ppm
    truth, data, out = (folder / (serial + n) for n in ("-truth.yaml", ".csv", ".yaml"))
    truth.write_text(yaml.safe_dump(spec))
    run("simulate", "--spec", truth, "--plan", PLAN, "--out", data, "--seed", seed)
    run("fit", "--plan", PLAN, "--data", data, "--out", out, "--serial", serial, "--test-date", test_date)
    return out


@pytest.fixture(scope="module")
def lot(tmp_path_factory):
    folder = tmp_path_factory.mktemp("lot")
    return [simulate_unit(folder, "A%02d" % i, 6 + BIAS_SPREAD_DEG_H * z, 2000 + EPS_K_SPREAD_PPM * z, 100 + i,
                          "2025-03-%02d" % (i + 1)) for i, z in enumerate(Z)]


def limits_file(folder, bias_max, eps_max=2500):
    p = folder / ("limits-%g.yaml" % bias_max)
    p.write_text("gyrocal_limits: 1\nlimits:\n  bias_deg_h: {max_abs: %r}\n  eps_K_ppm: {max_abs: %r}\n"
                 "decision: {coverage_k: 2, rule: iso14253}\n" % (bias_max, eps_max))
    return p


def value_sigma(spec_path, key):
    p = yaml.safe_load(open(spec_path))["parameters"][key]
    return p["value"], p["sigma"]


def by_hand(values, lo, hi):
    n = len(values)
    mean = sum(values) / n
    sd = math.sqrt(sum((x - mean) ** 2 for x in values) / (n - 1))
    cpk = min(hi - mean, mean - lo) / (3 * sd)
    half = 1.959963984540054 * math.sqrt(1 / (9 * n) + cpk * cpk / (2 * (n - 1)))
    return mean, sd, (hi - lo) / (6 * sd), cpk, [cpk - half, cpk + half]


def lot_json(db, lot_name, limits, code=0):
    r = run("fleet", "lot", "--db", db, "--lot", lot_name, "--limits", limits, "--format", "json", check=False)
    assert r.returncode == code, r.stderr
    return json.loads(r.stdout)


def test_lot_statistics_match_the_formulas_on_the_spec_values(lot, tmp_path):
    db = "sqlite:%s" % (tmp_path / "f.db")
    run("fleet", "add", "--db", db, "--lot", "A", *lot)
    j = lot_json(db, "A", limits_file(tmp_path, 15))
    assert (j["lot"], j["n"], j["verdict"]) == ("A", 8, "PASS")
    params = {p["name"]: p for p in j["parameters"]}
    for key, limit, spread in (("bias_deg_h", 15, BIAS_SPREAD_DEG_H), ("eps_K_ppm", 2500, EPS_K_SPREAD_PPM)):
        values = [value_sigma(s, key)[0] for s in lot]
        mean, sd, cp, cpk, ci = by_hand(values, -limit, limit)
        p = params[key]
        assert p["n"] == 8
        for got, want in ((p["mean"], mean), (p["sd"], sd), (p["cp"], cp), (p["cpk"], cpk),
                          (p["cpk_ci95"][0], ci[0]), (p["cpk_ci95"][1], ci[1])):
            assert got == pytest.approx(want, rel=1e-12)
        assert p["outside"] == [] and p["outliers"] == []
        # The truth: the known spread, and the fits' own sigmas, make the lot's sd.
        sigma = value_sigma(lot[0], key)[1]
        truth_sd = spread * math.sqrt(sum((z - sum(Z) / 8) ** 2 for z in Z) / 7)
        assert sd == pytest.approx(math.hypot(truth_sd, sigma), rel=0.6)


def test_a_tight_limit_names_the_units_outside_and_fails_the_lot(lot, tmp_path):
    db = "sqlite:%s" % (tmp_path / "f.db")
    run("fleet", "add", "--db", db, "--lot", "A", *lot)
    j = lot_json(db, "A", limits_file(tmp_path, 6.5), code=1)
    assert j["verdict"] == "FAIL"
    bias = next(p for p in j["parameters"] if p["name"] == "bias_deg_h")
    outside, inconclusive = [], []
    for i, s in enumerate(lot):  # ISO 14253, k = 2
        v, sg = value_sigma(s, "bias_deg_h")
        if abs(v) - 2 * sg > 6.5:
            outside.append("A%02d" % i)
        elif abs(v) + 2 * sg > 6.5:
            inconclusive.append("A%02d" % i)
    assert outside and bias["outside"] == outside and bias["inconclusive"] == inconclusive
    with sqlite3.connect(tmp_path / "f.db") as c:
        assert c.execute("SELECT count(*), sum(verdict = 'FAIL') FROM acceptance").fetchone() == (8, len(outside))


def test_the_lot_report_page_has_the_verdict_table_and_charts_or_is_refused_before_recording(lot, tmp_path):
    db = tmp_path / "f.db"
    run("fleet", "add", "--db", db, "--lot", "A", *lot)
    limits = limits_file(tmp_path, 6.5)
    # No folder for the page: refused before any result is recorded.
    r = run("fleet", "lot", "--db", db, "--lot", "A", "--limits", limits, "--report", tmp_path / "no" / "lot.html",
            check=False)
    refused(r, "lot.html")
    with sqlite3.connect(db) as c:
        assert c.execute("SELECT count(*) FROM acceptance").fetchone() == (0,)
    page = tmp_path / "lot.html"
    r = run("fleet", "lot", "--db", db, "--lot", "A", "--limits", limits, "--report", page, "--format", "json",
            check=False)
    assert r.returncode == 1, r.stderr
    j, html = json.loads(r.stdout), page.read_text()
    assert "<h1>Lot A: FAIL</h1>" in html and "Rule: " + j["rule"] in __import__("html").unescape(html)
    bias = next(p for p in j["parameters"] if p["name"] == "bias_deg_h")
    row = html[html.index("<code>bias_deg_h</code>"):].split("</tr>")[0]
    assert "<td>" + ", ".join(bias["outside"]) + "</td>" in row and ">%d<" % bias["n"] in row
    # Both judged parameters, each with its three charts.
    assert html.count("<svg") == 3 * len(j["parameters"]) == 6 and "CUSUM" in html


def test_an_outlier_is_named(lot, tmp_path):
    out = simulate_unit(tmp_path, "OUT1", 40.0, 2000, 7, "2025-03-20")
    db = "sqlite:%s" % (tmp_path / "f.db")
    run("fleet", "add", "--db", db, "--lot", "A", *lot, out)
    j = lot_json(db, "A", limits_file(tmp_path, 50))
    bias = next(p for p in j["parameters"] if p["name"] == "bias_deg_h")
    assert bias["outliers"] == ["OUT1"]
    eps = next(p for p in j["parameters"] if p["name"] == "eps_K_ppm")
    assert eps["outliers"] == []


def test_specs_given_as_help_shows_them_or_bare_are_added_alike(lot, tmp_path):
    # `--spec S` read the literal --spec as a file name ("--spec: cannot open file").
    db = tmp_path / "f.db"
    r = run("fleet", "add", "--db", db, "--spec", lot[0], "--lot", "A", lot[1])
    assert r.stdout.count("added ") == 2, r.stdout
    with sqlite3.connect(db) as c:
        assert c.execute("SELECT count(*) FROM calibrations").fetchone() == (2,)


def test_the_same_spec_or_the_same_data_is_one_row(lot, tmp_path):
    db = tmp_path / "f.db"
    run("fleet", "add", "--db", db, "--lot", "A", lot[0], lot[1])
    r = run("fleet", "add", "--db", db, lot[0])
    assert "already registered" in r.stdout and "the same spec" in r.stdout
    # A refit of the same data (another spec file) is the same calibration.
    refit = tmp_path / "refit.yaml"
    run("fit", "--plan", PLAN, "--data", str(lot[0])[:-5] + ".csv", "--out", refit, "--serial", "A00",
        "--test-date", "2025-03-01")
    assert "the same unit and data files" in run("fleet", "add", "--db", db, refit).stdout
    with sqlite3.connect(db) as c:
        assert c.execute("SELECT count(*) FROM calibrations").fetchone() == (2,)
        assert c.execute("SELECT count(*) FROM units").fetchone() == (2,)
        assert c.execute("SELECT version FROM schema_version").fetchone() == (2,)


def test_a_lot_given_again_with_a_registered_spec_is_set_or_refused(lot, tmp_path):
    db = tmp_path / "f.db"
    run("fleet", "add", "--db", db, lot[0])  # no lot yet
    r = run("fleet", "add", "--db", db, "--lot", "L1", lot[0])  # the same spec, now with its lot
    assert "already registered" in r.stdout
    with sqlite3.connect(db) as c:
        assert c.execute("SELECT lot FROM units WHERE serial = 'A00'").fetchone() == ("L1",)
    r = run("fleet", "add", "--db", db, "--lot", "L2", lot[0], check=False)
    assert r.returncode == 2 and "registered in lot 'L1', not 'L2'" in r.stderr, r.stderr
    with sqlite3.connect(db) as c:
        assert c.execute("SELECT lot FROM units WHERE serial = 'A00'").fetchone() == ("L1",)


def test_a_unit_made_inconclusive_by_its_warnings_is_named_with_the_reason(lot, tmp_path):
    db = tmp_path / "f.db"
    warned = tmp_path / "warned.yaml"
    warned.write_text(open(lot[1]).read().rstrip("\n") +
                      "\nwarnings:\n  - \"the model misses the data beyond its noise (chi2/dof 3.1)\"\n")
    run("fleet", "add", "--db", db, "--lot", "W", lot[0], warned)
    limits = limits_file(tmp_path, 100)
    j = lot_json(db, "W", limits, code=3)  # INCONCLUSIVE
    assert j["verdict"] == "INCONCLUSIVE"
    units = {u["serial"]: u for u in j["units"]}
    assert units["A00"]["verdict"] == "PASS" and "reason" not in units["A00"]
    assert units["A01"]["verdict"] == "INCONCLUSIVE"
    assert "decision.on_warning: inconclusive" in units["A01"]["reason"]
    assert "chi2/dof 3.1" in units["A01"]["reason"]
    table = run("fleet", "lot", "--db", db, "--lot", "W", "--limits", limits, check=False).stdout
    assert "unit A01: INCONCLUSIVE: the spec carries 1 warning" in table, table


def test_bad_input_exits_2_and_writes_nothing(lot, tmp_path):
    db = tmp_path / "f.db"
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(lot[1]).read().replace("gyrocal_spec: 1", "gyrocal_spec: 9"))
    r = run("fleet", "add", "--db", db, lot[0], bad, check=False)
    assert r.returncode == 2 and str(bad) in r.stderr
    assert not db.exists()
    r = run("fleet", "add", "--db", db, NOMINAL, check=False)
    assert r.returncode == 2 and "no provenance" in r.stderr and not db.exists()
    r = run("fleet", "add", "--db", "mysql://lab/fleet", lot[0], check=False)
    assert r.returncode == 2 and "unknown database URL" in r.stderr
    # A misspelt scheme is refused too, not taken for a file named 'sqlit:f.db'.
    r = run("fleet", "add", "--db", "sqlit:typo.db", lot[0], check=False)
    assert r.returncode == 2 and "unknown database URL" in r.stderr
    assert not any(p.startswith("sqlit") for p in os.listdir("."))
    r = run("fleet", "list", "--db", tmp_path / "missing.db", check=False)
    assert r.returncode == 2 and "no such fleet database" in r.stderr
    # A unit belongs to one lot.
    run("fleet", "add", "--db", db, "--lot", "A", lot[0])
    run("fleet", "add", "--db", db, "--lot", "A", lot[3])
    other = tmp_path / "other-lot.yaml"
    run("fit", "--plan", PLAN, "--data", str(lot[3])[:-5] + ".csv", "--out", other, "--serial", "A03",
        "--test-date", "2026-03-01", "--bin-s", "5")
    r = run("fleet", "add", "--db", db, "--lot", "B", other, check=False)
    assert r.returncode == 2 and "registered in lot 'A'" in r.stderr


def test_a_newer_schema_is_refused(lot, tmp_path):
    db = tmp_path / "f.db"
    run("fleet", "add", "--db", db, lot[0])
    with sqlite3.connect(db) as c:
        c.execute("UPDATE schema_version SET version = 99")
    r = run("fleet", "list", "--db", db, check=False)
    assert r.returncode == 2 and "schema 99, newer" in r.stderr


def test_a_version_1_registry_is_migrated_keeping_its_rows(lot, tmp_path):
    db = tmp_path / "f.db"
    run("fleet", "add", "--db", db, "--lot", "M", lot[0])
    run("fleet", "lot", "--db", db, "--lot", "M", "--limits", limits_file(tmp_path, 100))
    with sqlite3.connect(db) as c:  # back to version 1's acceptance table
        c.execute("ALTER TABLE acceptance DROP COLUMN reason")
        c.execute("UPDATE schema_version SET version = 1")
    assert "A00" in run("fleet", "list", "--db", db).stdout
    with sqlite3.connect(db) as c:
        assert c.execute("SELECT version FROM schema_version").fetchone() == (2,)
        assert c.execute("SELECT count(*), count(reason) FROM acceptance").fetchone() == (1, 0)


def copies(lot, folder, n):
    """n specs of distinct units: the first spec with its serial changed, and
    its data's SHA-256 (one log is one unit's: the registry refuses a log
    under two serials)."""
    text = open(lot[0]).read()
    paths = []
    for i in range(n):
        p = folder / ("K%03d.yaml" % i)
        copy = re.sub(r"(?m)^(\s+)sha256: [0-9a-f]{64}$", lambda m: m.group(1) + "sha256: '%064x'" % (i + 1), text)
        assert copy != text
        p.write_text(copy.replace("serial: A00", "serial: K%03d" % i))
        paths.append(p)
    return paths


def test_one_log_under_two_serials_is_refused(lot, tmp_path):
    """A spec copied and its serial edited: the same data's SHA-256 under a
    second unit would count one run twice in the lot's statistics."""
    db = tmp_path / "f.db"
    run("fleet", "add", "--db", db, "--lot", "L1", lot[0])
    twin = tmp_path / "twin.yaml"
    twin.write_text(open(lot[0]).read().replace("serial: A00", "serial: Z77"))
    r = subprocess.run([BINARY, "fleet", "add", "--db", str(db), "--lot", "L1", str(twin)], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert "is already registered as a calibration of unit 'A00', not 'Z77': one log under two serials" in r.stderr
    with sqlite3.connect(db) as c:
        assert c.execute("SELECT count(*) FROM units").fetchone() == (1,)
        assert c.execute("SELECT count(*) FROM calibrations").fetchone() == (1,)


def test_four_writers_at_once_lose_and_duplicate_nothing(lot, tmp_path):
    db = tmp_path / "f.db"
    specs = copies(lot, tmp_path, 24)
    # Each writer adds its own six and everyone's first six.
    procs = [subprocess.Popen([BINARY, "fleet", "add", "--db", str(db), "--lot", "K", *map(str, specs[:6] + specs[6 * w:6 * w + 6])],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for w in range(4)]
    for p in procs:
        _, err = p.communicate()
        assert p.returncode == 0, err
    with sqlite3.connect(db) as c:
        assert c.execute("SELECT count(*), count(DISTINCT spec_sha256) FROM calibrations").fetchone() == (24, 24)
        n = c.execute("SELECT count(*) FROM parameters").fetchone()[0]
        assert n == 24 * len(yaml_params(specs[0]))


def yaml_params(spec):
    """The parameters and noise terms a gyro's spec file holds."""
    s = yaml.safe_load(open(spec))
    return list(s["parameters"]) + list(s["noise"])


def test_kill_9_mid_add_leaves_no_half_calibration(lot, tmp_path):
    db = tmp_path / "f.db"
    specs = copies(lot, tmp_path, 150)
    run("fleet", "add", "--db", db, specs[0])  # the schema in place
    p = subprocess.Popen([BINARY, "fleet", "add", "--db", str(db), *map(str, specs)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    # Killed once it is writing: some calibrations in, most not.
    deadline = time.time() + 60
    while time.time() < deadline:
        with sqlite3.connect(db) as c:
            if c.execute("SELECT count(*) FROM calibrations").fetchone()[0] >= 20:
                break
        time.sleep(0.005)
    p.send_signal(signal.SIGKILL)
    p.wait()
    with sqlite3.connect(db) as c:
        assert 20 <= c.execute("SELECT count(*) FROM calibrations").fetchone()[0] < 150
    with sqlite3.connect(db) as c:
        counts = [n for (n,) in c.execute(
            "SELECT (SELECT count(*) FROM parameters p WHERE p.calibration_id = c.id) FROM calibrations c")]
    assert counts and set(counts) == {len(yaml_params(specs[0]))}, counts  # every calibration whole
    run("fleet", "add", "--db", db, *specs)
    with sqlite3.connect(db) as c:
        assert c.execute("SELECT count(*) FROM calibrations").fetchone() == (150,)


def test_history_gives_the_drift_and_the_recalibration_date(tmp_path):
    dates = ["2023-01-01", "2024-01-01", "2025-01-01"]
    specs = []
    for i, (b, d) in enumerate(zip([3.0, 5.0, 7.0], dates)):  # the same serial, three test dates
        specs.append(tmp_path / ("D1-%d.yaml" % i))
        os.rename(simulate_unit(tmp_path, "D1", b, 2000, 30 + i, d), specs[-1])
    db = tmp_path / "f.db"
    run("fleet", "add", "--db", db, "--lot", "D", *specs)
    r = run("fleet", "history", "--db", db, "--serial", "D1", "--limits", limits_file(tmp_path, 10), "--format", "json")
    h = json.loads(r.stdout)
    bias = next(p for p in h["parameters"] if p["name"] == "bias_deg_h")
    # Weighted least squares by hand over years from the last date.
    import datetime
    day = lambda d: (datetime.date.fromisoformat(d) - datetime.date(1970, 1, 1)).days
    t = [(day(d) - day(dates[-1])) / 365.25 for d in dates]
    v, s = zip(*(value_sigma(x, "bias_deg_h") for x in specs))
    w = [1 / x ** 2 for x in s]
    sw, st, stt = sum(w), sum(a * b for a, b in zip(w, t)), sum(a * b * b for a, b in zip(w, t))
    sv, stv = sum(a * b for a, b in zip(w, v)), sum(a * b * c for a, b, c in zip(w, t, v))
    det = sw * stt - st * st
    a, b = (stt * sv - st * stv) / det, (sw * stv - st * sv) / det
    chi2 = sum(((vi - a - b * ti) / si) ** 2 for vi, ti, si in zip(v, t, s))
    scale = max(1.0, math.sqrt(chi2))
    assert bias["drift"]["rate_per_year"] == pytest.approx(b, rel=1e-9)
    assert bias["drift"]["sigma_per_year"] == pytest.approx(math.sqrt(sw / det) * scale, rel=1e-9)
    assert b == pytest.approx(2.0 * 365 / 365.25, abs=4 * math.sqrt(sw / det) * scale)  # the truth: 2 deg/h a year
    # The date by hand: the first day the 2-sigma band reaches 10 deg/h.
    va, vb, cab = stt / det * scale ** 2, sw / det * scale ** 2, -st / det * scale ** 2
    d = 0
    while a + b * d / 365.25 + 2 * math.sqrt(va + 2 * d / 365.25 * cab + (d / 365.25) ** 2 * vb) < 10:
        d += 1
    want = (datetime.date.fromisoformat(dates[-1]) + datetime.timedelta(days=d)).isoformat()
    assert bias["recalibration_date"] == want and h["recalibration_date"] == want
    assert h["recalibration_parameter"] == "bias_deg_h"
    table = run("fleet", "history", "--db", db, "--serial", "D1", "--limits", limits_file(tmp_path, 10)).stdout
    assert "recalibrate by " + want in table
    # One calibration of the unit: no drift, and it says why; no limits: it says so.
    run("fleet", "add", "--db", db, "--lot", "D", simulate_unit(tmp_path, "D2", 3.0, 2000, 40, dates[0]))
    one = run("fleet", "history", "--db", db, "--serial", "D2", "--limits", limits_file(tmp_path, 10)).stdout
    assert "recalibrate by (no drift: measured in 1 calibration, a drift needs two)" in one, one
    assert "no drift band reaches a limit within 100 years, or no limited parameter has two" in one, one
    plain = run("fleet", "history", "--db", db, "--serial", "D1").stdout
    assert "recalibration: no limits given (--limits L gives a date" in plain, plain


def test_a_triad_and_an_imu_register_their_keys(tmp_path):
    triad_plan = os.path.join(SOURCE, "testplans", "triad_12_position.yaml")
    run("simulate", "--spec", NOMINAL, "--plan", triad_plan, "--out", tmp_path / "t.csv", "--seed", 3)
    run("fit", "--plan", triad_plan, "--data", tmp_path / "t.csv", "--out", tmp_path / "t.yaml", "--serial", "T1")
    run("fit", "--plan", os.path.join(SOURCE, "testplans", "imu_ferraris.yaml"), "--data",
        os.path.join(SOURCE, "data", "imu", "ferraris_session.csv"), "--out", tmp_path / "i.yaml", "--serial", "I1")
    db = tmp_path / "f.db"
    run("fleet", "add", "--db", db, "--lot", "T", tmp_path / "t.yaml", tmp_path / "i.yaml")
    listing = run("fleet", "list", "--db", db).stdout
    assert " triad " in listing and " imu " in listing
    triad = yaml.safe_load(open(tmp_path / "t.yaml"))
    with sqlite3.connect(db) as c:
        rows = dict(((n, (v, s, st)) for n, v, s, st in c.execute(
            "SELECT name, value, sigma, state FROM parameters p JOIN calibrations c ON c.id = p.calibration_id "
            "JOIN units u ON u.id = c.unit_id WHERE u.serial = 'T1'")))
        x = triad["axes"]["x"]["parameters"]["bias_deg_h"]
        assert rows["x.bias_deg_h"] == (x["value"], x["sigma"], "value")
        assert rows["z.eps_K_ppm"][2] == "undetermined"
        imu = dict(c.execute("SELECT name, value FROM parameters p JOIN calibrations c ON c.id = p.calibration_id "
                             "JOIN units u ON u.id = c.unit_id WHERE u.serial = 'I1'"))
        acc = yaml.safe_load(open(tmp_path / "i.yaml"))["accelerometer"]["axes"]["y"]["parameters"]["bias_m_s2"]
        assert imu["acc.y.bias_m_s2"] == acc["value"]
    # The lot of both, judged on each gyro's bias (all.bias_deg_h: a row per gyro).
    limits = tmp_path / "triad-limits.yaml"
    limits.write_text("gyrocal_limits: 1\nlimits:\n  all.bias_deg_h: {max_abs: 5000}\n")
    j = lot_json(db, "T", limits)
    params = {p["name"]: p for p in j["parameters"]}
    assert sorted(params) == ["x.bias_deg_h", "y.bias_deg_h", "z.bias_deg_h"]
    for axis in "xyz":
        got = params[axis + ".bias_deg_h"]
        values = []
        for spec in ("t.yaml", "i.yaml"):
            p = yaml.safe_load(open(tmp_path / spec))["axes"][axis]["parameters"]["bias_deg_h"]
            if "value" in p and not p.get("undetermined"):
                values.append(p["value"])
        assert got["n"] == len(values) and got["mean"] == pytest.approx(sum(values) / len(values), rel=1e-12)


def test_the_variables_plan_states_k_and_judges_the_quality_indices(lot, tmp_path):
    from statistics import NormalDist
    db = "sqlite:%s" % (tmp_path / "f.db")
    run("fleet", "add", "--db", db, "--lot", "A", *lot)
    # k for n 8, AQL 2.5%, producer's risk 5%, by hand (Python's NormalDist).
    zp, za, n = NormalDist().inv_cdf(1 - 0.025), NormalDist().inv_cdf(0.95), 8
    a, c = 1 - za * za / (2 * n), zp * zp - za * za / n
    k = (2 * zp - math.sqrt(4 * zp * zp - 4 * a * c)) / (2 * a)
    for bias_max, verdict in ((15, "PASS"), (8, "FAIL")):
        r = run("fleet", "lot", "--db", db, "--lot", "A", "--limits", limits_file(tmp_path, bias_max), "--rule",
                "variables", "--aql", "2.5", "--format", "json", check=False)
        j = json.loads(r.stdout)
        assert j["plan"]["aql"] == 0.025 and j["verdict"] == verdict and r.returncode == (0 if verdict == "PASS" else 1)
        bias = next(p for p in j["parameters"] if p["name"] == "bias_deg_h")
        values = [value_sigma(s, "bias_deg_h")[0] for s in lot]
        mean, sd = by_hand(values, -bias_max, bias_max)[:2]
        assert bias["k"] == pytest.approx(k, rel=1e-9)
        assert bias["q_upper"] == pytest.approx((bias_max - mean) / sd, rel=1e-12)
        assert bias["q_lower"] == pytest.approx((mean + bias_max) / sd, rel=1e-12)
        assert bias["plan_verdict"] == ("PASS" if (bias_max - mean) / sd >= k else "FAIL") == verdict
    r = run("fleet", "lot", "--db", db, "--lot", "A", "--limits", limits_file(tmp_path, 15), "--rule", "z19", check=False)
    assert r.returncode == 2 and "--rule z19" in r.stderr


def test_the_control_charts_name_a_shift(lot, tmp_path):
    # The lot in test-date order, then a unit with its bias 25 deg/h off.
    late = simulate_unit(tmp_path, "Z9", 31.0, 2000, 9, "2025-04-01")
    db = tmp_path / "f.db"
    run("fleet", "add", "--db", db, "--lot", "A", *lot, late)
    r = run("fleet", "chart", "--db", db, "--parameter", "bias_deg_h", "--lot", "A", "--format", "json")
    j = json.loads(r.stdout)
    values = [value_sigma(s, "bias_deg_h")[0] for s in lot + [late]]  # the dates are in this order
    mr = sum(abs(b - a) for a, b in zip(values, values[1:])) / (len(values) - 1)
    assert j["n"] == 9 and j["center"] == pytest.approx(sum(values) / 9, rel=1e-12)
    assert j["sigma"] == pytest.approx(mr / 1.128, rel=1e-12)
    assert [p["serial"] for p in j["shewhart"]["outside"]] == ["Z9"]
    z = j["center"]
    for p, v in zip(j["points"], values):
        z = 0.2 * v + 0.8 * z
        assert p["ewma"] == pytest.approx(z, rel=1e-12)
    # The tabular CUSUM, k 0.5 and h 5 sigma, by its recursion.
    k, h, hi, lo = 0.5 * j["sigma"], 5 * j["sigma"], 0.0, 0.0
    signals = []
    for p, v, s in zip(j["points"], values, lot + [late]):
        hi, lo = max(0.0, v - (j["center"] + k) + hi), max(0.0, (j["center"] - k) - v + lo)
        assert (p["cusum_hi"], p["cusum_lo"]) == (pytest.approx(hi, abs=1e-9), pytest.approx(lo, abs=1e-9))
        if hi > h or lo > h:
            signals.append(s.name[:-5])
    assert j["cusum"]["h"] == pytest.approx(h) and [p["serial"] for p in j["cusum"]["outside"]] == signals
    page = tmp_path / "chart.html"
    table = run("fleet", "chart", "--db", db, "--parameter", "bias_deg_h", "--out", page).stdout
    assert "outside the Shewhart limits: Z9 2025-04-01" in table
    html = page.read_text()
    assert html.count("<svg") == 3 and "Shewhart: Z9 2025-04-01" in html and "CUSUM (k 0.5 sigma, h 5 sigma)" in html
    r = run("fleet", "chart", "--db", db, "--parameter", "no_such_key", "--out", tmp_path / "x.html", check=False)
    assert r.returncode == 2 and "no parameter 'no_such_key' in the registry" in r.stderr and not (tmp_path / "x.html").exists()


def test_a_lot_judged_again_against_the_same_limits_reads_the_recorded_results(lot, tmp_path):
    db = tmp_path / "f.db"
    run("fleet", "add", "--db", db, "--lot", "A", *lot)
    limits = limits_file(tmp_path, 6.5)
    first = lot_json(db, "A", limits, code=1)
    # The registered specs spoiled: the same limits (by SHA-256) need none of them.
    with sqlite3.connect(db) as c:
        c.execute("UPDATE calibrations SET spec = X'00'")
        assert c.execute("SELECT count(*) FROM acceptance_results").fetchone() == (8 * 2,)
    assert lot_json(db, "A", limits, code=1) == first
    r = run("fleet", "lot", "--db", db, "--lot", "A", "--limits", limits_file(tmp_path, 7), check=False)
    assert r.returncode == 2 and "the registered spec of unit 'A00'" in r.stderr


# Hostile input: every refusal exits 2, names the option or file, and writes nothing.

def registry_state(db):
    """The registry's file and every row: what a refusal must leave as it was."""
    with sqlite3.connect(db) as c:
        rows = list(c.iterdump())
    return db.read_bytes(), rows


def test_every_refusal_of_a_fleet_writer_says_nothing_written_and_changes_nothing(lot, tmp_path):
    db = tmp_path / "f.db"
    run("fleet", "add", "--db", db, "--lot", "A", lot[0], lot[1])
    before = registry_state(db)
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(lot[2]).read().replace("gyrocal_spec: 1", "gyrocal_spec: 9"))
    other = tmp_path / "A01-again.yaml"  # the unit of lot[1], from other data
    run("fit", "--plan", PLAN, "--data", str(lot[3])[:-5] + ".csv", "--out", other, "--serial", "A01",
        "--test-date", "2026-03-01")
    l1, l2 = tmp_path / "l1.yaml", tmp_path / "l2.yaml"  # a new unit given two lots by its specs
    for path, lot_name, data in ((l1, "L1", lot[4]), (l2, "L2", lot[5])):
        spec = yaml.safe_load(open(data))
        spec["gyro"]["serial"], spec["provenance"]["lot"] = "N1", lot_name
        path.write_text(yaml.safe_dump(spec))
    newer = tmp_path / "newer.db"
    run("fleet", "add", "--db", newer, lot[0])
    with sqlite3.connect(newer) as c:
        c.execute("UPDATE schema_version SET version = 99")
    cases = [
        (("fleet", "add", "--db", db, lot[2], bad), str(bad)),                        # a bad spec among good ones
        (("fleet", "add", "--db", db, "--lot", "B", lot[2], other), "registered in lot 'A', not 'B'"),  # lot[2] first
        (("fleet", "add", "--db", db, lot[2], l1, l2), "is in lot 'L1' by %s (given before it), not 'L2'" % l1),
        (("fleet", "add", "--db", db, "--lot", "", lot[2]), "--lot: an empty value"),
        (("fleet", "add", "--lot", "A", lot[2]), "'--db' is required"),               # an option error
        (("fleet", "add", "--db", "sqlite::memory:", lot[2]), "in-memory database keeps nothing"),
        (("fleet", "add", "--db", newer, lot[2]), "newer than this gyrocal's"),
        (("fleet", "add-failure", "--db", db, "--serial", "", "--job-plan", PLAN, "--job-data", "x.csv",
          "--error", "e"), "--serial: an empty value"),
        (("fleet", "lot", "--db", db, "--lot", "Z", "--limits", limits_file(tmp_path, 15)), "no calibrations"),
        (("fleet", "lot", "--db", db, "--lot", "A", "--limits", tmp_path / "missing.yaml"), "missing.yaml"),
        (("fleet", "lot", "--db", db, "--lot", "A", "--limits", limits_file(tmp_path, 15), "--aql", "0"),
         "--aql 0: must be"),
    ]
    for args, why in cases:
        r = run(*args, check=False)
        refused(r, why, "nothing written")
        assert r.stderr.count("nothing written") == 1, r.stderr
        assert registry_state(db) == before, args
    with sqlite3.connect(newer) as c:
        assert c.execute("SELECT count(*) FROM calibrations").fetchone() == (1,)
    # No new registry is made for a batch that contradicts itself.
    refused(run("fleet", "add", "--db", tmp_path / "new.db", l1, l2, check=False), "not 'L2'", "nothing written")
    assert not (tmp_path / "new.db").exists()


def refused(r, *words):
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    assert "Traceback" not in r.stderr, r.stderr
    for w in words:
        assert w in r.stderr, r.stderr


def test_an_output_naming_the_database_is_refused_in_any_spelling(lot, tmp_path):
    db = tmp_path / "lot.sqlite"
    run("fleet", "add", "--db", db, "--lot", "L1", *lot[:3])
    before = db.read_bytes()
    os.symlink(db, tmp_path / "link.sqlite")
    for db_arg, out, why in ((db, db, "the same file as the input --db"),
                             ("sqlite:%s" % db, "./lot.sqlite", "the same file as the input --db"),
                             (db, "link.sqlite", "the same file as the input --db"),
                             ("./lot.sqlite", db, "the same file as the input --db"),
                             (db, "./lot.sqlite-wal", "the fleet database's own wal file")):
        r = subprocess.run([BINARY, "fleet", "chart", "--db", str(db_arg), "--parameter", "bias_deg_h", "--lot", "L1",
                            "--out", str(out)], capture_output=True, text=True, cwd=tmp_path)
        refused(r, "--out names " + why)
        assert db.read_bytes() == before and not (tmp_path / "lot.sqlite-wal").exists()
    assert run("fleet", "list", "--db", db).stdout.count(" L1 ") == 3


def test_a_db_that_is_not_a_database_file_is_refused_before_sqlite_opens_it(lot, tmp_path):
    assert not os.path.exists("/dev/null-journal")
    refused(run("fleet", "add", "--db", "/dev/null", lot[0], check=False), "/dev/null: not a fleet database")
    assert not os.path.exists("/dev/null-journal") and not os.path.exists("/dev/null-wal")
    os.mkfifo(tmp_path / "fifo")
    refused(run("fleet", "list", "--db", tmp_path / "fifo", check=False), "not a fleet database: a FIFO")
    refused(run("fleet", "add", "--db", tmp_path, lot[0], check=False), "not a fleet database: a folder")
    empty = tmp_path / "empty.csv"
    empty.write_bytes(b"")
    refused(run("fleet", "add", "--db", empty, lot[0], check=False), "not a fleet database (an empty file)")
    assert empty.read_bytes() == b""
    csv = tmp_path / "data.csv"
    csv.write_text("t_s,rate_deg_h\n0,1\n")
    refused(run("fleet", "add", "--db", "sqlite:%s" % csv, lot[0], check=False), "no SQLite header")
    assert csv.read_text() == "t_s,rate_deg_h\n0,1\n"
    refused(run("fleet", "add", "--db", "sqlite::memory:", lot[0], check=False), "in-memory database keeps nothing")
    assert sorted(os.listdir(tmp_path)) == ["data.csv", "empty.csv", "fifo"]
    # Where no file exists a database is made, whole (its header) at once.
    run("fleet", "add", "--db", tmp_path / "new.db", lot[0])
    assert (tmp_path / "new.db").read_bytes()[:16] == b"SQLite format 3\0"
    assert not [n for n in os.listdir(tmp_path) if ".new-" in n]


def test_a_new_registry_has_the_mode_of_any_new_file(lot, tmp_path):
    # 0666 less the umask, as a lab's shared folder expects (it was 0600).
    for mask, mode in ((0o022, 0o644), (0o002, 0o664), (0o077, 0o600)):
        db = tmp_path / ("umask%03o.db" % mask)
        r = subprocess.run([BINARY, "fleet", "add", "--db", str(db), str(lot[0])], capture_output=True, text=True,
                           umask=mask)
        assert r.returncode == 0, r.stderr
        assert stat.S_IMODE(os.stat(db).st_mode) == mode, (oct(mask), oct(os.stat(db).st_mode))
        # An existing registry keeps its own.
        os.chmod(db, 0o640)
        r = subprocess.run([BINARY, "fleet", "add", "--db", str(db), str(lot[1])], capture_output=True, text=True,
                           umask=mask)
        assert r.returncode == 0 and stat.S_IMODE(os.stat(db).st_mode) == 0o640, r.stderr
    db = tmp_path / "by-fit.db"  # fit --db makes it the same way
    r = subprocess.run([BINARY, "fit", "--plan", PLAN, "--data", str(lot[0])[:-5] + ".csv", "--out",
                        str(tmp_path / "f.yaml"), "--serial", "F1", "--db", str(db)], capture_output=True, text=True,
                       umask=0o022)
    assert r.returncode == 0 and stat.S_IMODE(os.stat(db).st_mode) == 0o644, r.stderr


def test_an_empty_serial_or_lot_is_refused_not_taken_for_all(lot, tmp_path):
    db = tmp_path / "f.db"
    run("fleet", "add", "--db", db, "--lot", "A", *lot[:2])
    refused(run("fleet", "list", "--db", db, "--serial", "", check=False), "--serial: an empty value")
    refused(run("fleet", "list", "--db", db, "--lot", "", check=False), "--lot: an empty value")
    refused(run("fleet", "history", "--db", db, "--serial", "", check=False), "--serial: an empty value")
    refused(run("fleet", "chart", "--db", db, "--parameter", "bias_deg_h", "--lot", "", check=False),
            "--lot: an empty value")
    refused(run("fleet", "lot", "--db", db, "--lot", "", "--limits", limits_file(tmp_path, 15), check=False),
            "--lot: an empty value")
    refused(run("fleet", "add", "--db", db, "--lot", "", lot[2], check=False), "--lot: an empty value")
    with sqlite3.connect(db) as c:
        assert c.execute("SELECT count(*) FROM calibrations").fetchone() == (2,)


def test_a_name_with_a_line_break_or_a_future_test_date_is_refused(lot, tmp_path):
    db = tmp_path / "f.db"
    refused(run("fleet", "add", "--db", db, "--lot", "L1\nL2", lot[0], check=False),
            "--lot 'L1\\nL2': holds a control character")
    refused(run("fleet", "add", "--db", db, "--lot", "L1 ", lot[0], check=False), "--lot 'L1 ': begins or ends")
    refused(run("fit", "--plan", PLAN, "--data", str(lot[0])[:-5] + ".csv", "--out", tmp_path / "x.yaml",
                "--test-date", "0000-01-01", check=False), "is before 1950-01-01")
    # A spec edited by hand carries what no option checked.
    spec = yaml.safe_load(open(lot[1]))
    spec["provenance"]["lot"] = "L1\tL2"
    tabbed = tmp_path / "tabbed.yaml"
    tabbed.write_text(yaml.safe_dump(spec))
    refused(run("fleet", "add", "--db", db, tabbed, check=False), "the lot 'L1\\tL2' holds a control character")
    spec = yaml.safe_load(open(lot[1]))
    fitted = str(spec["provenance"]["time_utc"])[:10]
    spec["provenance"]["test_date"] = "9999-12-31"
    late = tmp_path / "late.yaml"
    late.write_text(yaml.safe_dump(spec))
    refused(run("fleet", "add", "--db", db, late, check=False),
            "the test date '9999-12-31' is after the spec was fitted (%s)" % fitted)
    refused(run("fit", "--plan", PLAN, "--data", str(lot[0])[:-5] + ".csv", "--out", tmp_path / "x.yaml",
                "--test-date", "9999-12-31", check=False), "--test-date: '9999-12-31' is after today")
    assert not (tmp_path / "x.yaml").exists()
    assert not db.exists() or sqlite3.connect(db).execute("SELECT count(*) FROM calibrations").fetchone() == (0,)


def test_fit_db_registers_the_spec_it_writes_and_checks_the_db_first(lot, tmp_path):
    db, data = tmp_path / "f.db", str(lot[0])[:-5] + ".csv"
    out = tmp_path / "s.yaml"
    r = run("fit", "--plan", PLAN, "--data", data, "--out", out, "--serial", "Q1", "--test-date", "2025-05-01",
            "--db", db, "--lot", "L9")
    assert "registered %s: calibration #1 of unit Q1" % out in r.stdout
    with sqlite3.connect(db) as c:
        assert c.execute("SELECT serial, lot FROM units").fetchall() == [("Q1", "L9")]
        assert c.execute("SELECT spec FROM calibrations").fetchone()[0] == out.read_bytes()  # the bytes written
    listed = run("fleet", "list", "--db", db, "--serial", "Q1").stdout
    assert "L9" in listed and "2025-05-01" in listed
    # A bad --db is refused before the fit: no spec written.
    bad = tmp_path / "notes.txt"
    bad.write_text("lab notes\n")
    r = run("fit", "--plan", PLAN, "--data", data, "--out", tmp_path / "t.yaml", "--serial", "Q2", "--db", bad,
            check=False)
    refused(r, "not a fleet database")
    assert not (tmp_path / "t.yaml").exists() and bad.read_text() == "lab notes\n"
    refused(run("fit", "--plan", PLAN, "--data", data, "--out", tmp_path / "t.yaml", "--lot", "L9", check=False),
            "--lot: only with --db")
    refused(run("fit", "--plan", PLAN, "--data", data, "--out", tmp_path / "t.yaml", "--serial", "Q2",
                "--db", tmp_path / "no" / "f.db", check=False), "does not exist or cannot be written")
    assert not (tmp_path / "t.yaml").exists()
    # Another program's SQLite database is neither adopted nor changed.
    other = tmp_path / "other.db"
    with sqlite3.connect(other) as c:
        c.execute("CREATE TABLE foo (x)")
    before = other.read_bytes()
    refused(run("fleet", "add", "--db", other, out, check=False), "an SQLite database of another program (tables foo")
    assert other.read_bytes() == before
    refused(run("fit", "--plan", PLAN, "--data", data, "--out", db, "--db", db, check=False), "--db")
    # An IMU session's fit keeps its test date, its log's rows and the program's version.
    imu = tmp_path / "imu.yaml"
    run("fit", "--plan", os.path.join(SOURCE, "testplans", "imu_free_rotation.yaml"), "--data",
        os.path.join(SOURCE, "data", "imu", "hand_session.csv"), "--out", imu, "--serial", "IMU1",
        "--test-date", "2025-06-01", "--db", db)
    prov = yaml.safe_load(open(imu))["provenance"]
    assert str(prov["test_date"]) == "2025-06-01" and prov["data"][0]["rows"] > 20000 and prov["gyrocal_version"]
    assert "2025-06-01" in run("fleet", "list", "--db", db, "--serial", "IMU1").stdout
    # A spec the registry cannot take (no serial) is written, and the run says it is not registered.
    r = run("fit", "--plan", PLAN, "--data", data, "--out", tmp_path / "u.yaml", "--db", db, check=False)
    refused(r, "is written but not registered in", "fit again with --serial S")
    assert (tmp_path / "u.yaml").exists()


def test_fit_db_lot_is_in_the_spec_and_a_lot_conflict_writes_the_spec_and_names_the_refusal(lot, tmp_path):
    db = tmp_path / "f.db"
    run("fleet", "add", "--db", db, "--lot", "A", lot[0])  # A00 in lot A
    before = registry_state(db)
    out = tmp_path / "b.yaml"
    r = run("fit", "--plan", PLAN, "--data", str(lot[3])[:-5] + ".csv", "--out", out, "--serial", "A00",
            "--test-date", "2026-03-01", "--db", db, "--lot", "B", check=False)
    # The fit's outputs are in place before the registration, as for a spec
    # without a serial: the spec is kept, recording the lot it was given.
    refused(r, "%s is written but not registered in %s" % (out, db), "registered in lot 'A', not 'B'",
            "nothing was added to the registry", "its provenance.lot is 'B'", "fit again with --lot A")
    assert "nothing written" not in r.stderr
    assert yaml.safe_load(open(out))["provenance"]["lot"] == "B"
    assert registry_state(db) == before
    # Registered, the spec carries its lot: another registry takes it from the file.
    good = tmp_path / "c.yaml"
    run("fit", "--plan", PLAN, "--data", str(lot[4])[:-5] + ".csv", "--out", good, "--serial", "C1",
        "--test-date", "2026-03-01", "--db", db, "--lot", "C")
    assert yaml.safe_load(open(good))["provenance"]["lot"] == "C"
    run("fleet", "add", "--db", tmp_path / "other.db", good)
    with sqlite3.connect(tmp_path / "other.db") as c:
        assert c.execute("SELECT serial, lot FROM units").fetchall() == [("C1", "C")]
    assert "lot" not in yaml.safe_load(open(lot[0]))["provenance"]  # no --lot, no key


def fit_as(tmp_path, data_of, serial, model, test_date):
    out = tmp_path / ("%s-%s-%s-%s.yaml" % (serial, model, test_date, os.path.basename(str(data_of))[:-5]))
    run("fit", "--plan", PLAN, "--data", str(data_of)[:-5] + ".csv", "--out", out, "--serial", serial,
        "--model", model, "--test-date", test_date)
    return out


def test_history_is_per_unit_when_a_serial_names_two_models(lot, tmp_path):
    db = tmp_path / "f.db"
    g1 = fit_as(tmp_path, lot[0], "SN1", "G1", "2025-01-01")
    g2 = fit_as(tmp_path, lot[7], "SN1", "G2", "2025-06-01")
    run("fleet", "add", "--db", db, "--lot", "S", g1, g2)
    r = run("fleet", "history", "--db", db, "--serial", "SN1", check=False)
    refused(r, "serial 'SN1' names 2 units", "model 'G1' (gyro)", "model 'G2' (gyro)", "--model")
    h = json.loads(run("fleet", "history", "--db", db, "--serial", "SN1", "--model", "G2", "--format", "json").stdout)
    assert (h["serial"], h["model"], h["sensor"]) == ("SN1", "G2", "gyro")
    assert [c["test_date"] for c in h["calibrations"]] == ["2025-06-01"]
    bias = next(p for p in h["parameters"] if p["name"] == "bias_deg_h")
    assert "drift" not in bias and [p["value"] for p in bias["points"]] == [value_sigma(g2, "bias_deg_h")[0]]
    refused(run("fleet", "history", "--db", db, "--serial", "SN1", "--model", "G3", check=False),
            "unit 'SN1' model 'G3' has no calibrations")
    listing = run("fleet", "list", "--db", db, "--serial", "SN1").stdout
    assert " G1 " in listing and " G2 " in listing
    j = json.loads(run("fleet", "chart", "--db", db, "--parameter", "bias_deg_h", "--format", "json").stdout)
    assert [(p["serial"], p["model"]) for p in j["points"]] == [("SN1", "G1"), ("SN1", "G2")]


def test_two_calibrations_on_one_test_date_say_a_drift_needs_two_dates(lot, tmp_path):
    db = tmp_path / "f.db"
    run("fleet", "add", "--db", db, fit_as(tmp_path, lot[0], "D3", "G", "2025-02-02"),
        fit_as(tmp_path, lot[1], "D3", "G", "2025-02-02"))
    table = run("fleet", "history", "--db", db, "--serial", "D3", "--limits", limits_file(tmp_path, 10)).stdout
    assert ("recalibrate by (no drift: measured in 2 calibrations on 1 test date, a drift needs two test dates)"
            in table), table


def equal_units(lot, folder, n, bias_deg_h):
    """n units whose specs are one spec with its serial, data hash (one log
    is one unit's) and bias changed: sd 0."""
    spec = yaml.safe_load(open(lot[0]))
    spec["parameters"]["bias_deg_h"]["value"] = bias_deg_h
    paths = []
    for i in range(n):
        spec["gyro"]["serial"] = "E%d" % i
        for d in spec["provenance"]["data"]:
            d["sha256"] = "%064x" % (i + 1)
        p = folder / ("E%d.yaml" % i)
        p.write_text(yaml.safe_dump(spec, sort_keys=False))
        paths.append(p)
    return paths


def test_the_variables_plan_on_sd_0_is_inconclusive_with_its_reason(lot, tmp_path):
    db = tmp_path / "f.db"
    run("fleet", "add", "--db", db, "--lot", "E", *equal_units(lot, tmp_path, 4, 4.0))
    limits = limits_file(tmp_path, 4.0)  # every unit's bias exactly on the USL
    r = run("fleet", "lot", "--db", db, "--lot", "E", "--limits", limits, "--rule", "variables", "--format", "json",
            check=False)
    bias = next(p for p in json.loads(r.stdout)["parameters"] if p["name"] == "bias_deg_h")
    assert (bias["mean"], bias["sd"], bias["q_upper"], bias["q_lower"]) == (4.0, 0.0, None, None)
    assert bias["plan_verdict"] == "INCONCLUSIVE" and "sd 0: every unit equal" in bias["plan_reason"]
    assert r.returncode == 3
    table = run("fleet", "lot", "--db", db, "--lot", "E", "--limits", limits, "--rule", "variables", check=False).stdout
    assert "inf" not in table and "variables plan: k " in table and "INCONCLUSIVE (sd 0: every unit equal" in table
    over = run("fleet", "lot", "--db", db, "--lot", "E", "--limits", limits_file(tmp_path, 3.0), "--rule",
               "variables", "--format", "json", check=False)
    bias = next(p for p in json.loads(over.stdout)["parameters"] if p["name"] == "bias_deg_h")
    assert bias["plan_verdict"] == "FAIL" and over.returncode == 1


def test_noise_terms_carried_from_the_nominal_are_in_no_statistic(lot, tmp_path):
    """A fit without an Allan station carries its nominal's noise terms
    (value, no sigma): the registry keeps them as not measured, and the lot
    judges none of its units on them (it counted them and said PASS)."""
    specs = []
    for i in range(3):
        data, out = tmp_path / ("n%d.csv" % i), tmp_path / ("N%d.yaml" % i)
        run("simulate", "--spec", NOMINAL, "--plan", PLAN, "--out", data, "--seed", 300 + i)
        run("fit", "--plan", PLAN, "--data", data, "--out", out, "--serial", "N%d" % i, "--nominal", NOMINAL,
            "--test-date", "2025-04-0%d" % (i + 1))
        assert yaml.safe_load(open(out))["noise"]["N_deg_rt_h"] == {"value": 0.6}
        specs.append(out)
    db = tmp_path / "n.db"
    run("fleet", "add", "--db", db, "--lot", "N", *specs)
    with sqlite3.connect(db) as c:
        rows = c.execute("SELECT state, value, sigma FROM parameters WHERE name = 'N_deg_rt_h'").fetchall()
    assert rows == [("fixed", 0.6, None)] * 3
    limits = tmp_path / "n-limits.yaml"
    limits.write_text("gyrocal_limits: 1\nlimits:\n  N_deg_rt_h: {max: 1.0}\n  bias_deg_h: {max_abs: 100}\n")
    r = run("fleet", "lot", "--db", db, "--lot", "N", "--limits", limits, "--format", "json", check=False)
    n = next(p for p in json.loads(r.stdout)["parameters"] if p["name"] == "N_deg_rt_h")
    assert n["n"] == 0 and n["cpk"] is None, n


def test_a_data_hash_that_reads_as_a_number_is_refused(lot, tmp_path):
    """An unquoted hash of digits reads as a number ("1.0"), and the logs
    0...0e0 and 0...0e1 as one: the registry keys a log by 64 hex digits."""
    text = open(lot[0]).read()
    bad = tmp_path / "bad-sha.yaml"
    bad.write_text(re.sub(r"(?m)^(\s+)sha256: [0-9a-f]{64}$", lambda m: m.group(1) + "sha256: %064d" % 1, text))
    db = tmp_path / "s.db"
    r = run("fleet", "add", "--db", db, bad, check=False)
    assert r.returncode == 2 and "is not a SHA-256 (64 hex digits" in r.stderr and str(bad) in r.stderr, r.stderr


def test_an_option_s_bad_value_is_shown_with_what_it_must_be(lot, tmp_path):
    db = tmp_path / "f.db"
    run("fleet", "add", "--db", db, "--lot", "A", lot[0])
    limits = limits_file(tmp_path, 15)
    refused(run("fleet", "lot", "--db", db, "--lot", "A", "--limits", limits, "--aql", "0", check=False),
            "--aql 0: must be a percentage in (0, 50)")
    refused(run("fleet", "lot", "--db", db, "--lot", "A", "--limits", limits, "--rule", "z19", check=False),
            "--rule z19: must be every-unit or variables")
    refused(run("fleet", "history", "--db", db, "--serial", "A00", "--format", "xml", check=False),
            "--format xml: must be table or json")
    refused(run("fleet", "calibrate", "--jobs", tmp_path / "j.csv", "--db", db, "--workers", "0", check=False),
            "--workers 0: must be a number of workers (1 or more)")


def calibrate(tmp_path, text, db=None, env=None, binary=BINARY):
    jobs = tmp_path / "jobs.csv"
    if text is not None:
        jobs.write_text(text)
    db = db or tmp_path / "f.db"
    return subprocess.run([binary, "fleet", "calibrate", "--jobs", str(jobs), "--db", str(db), "--workers", "1"],
                          capture_output=True, text=True, env=env)


def test_calibrate_refuses_bad_jobs_in_one_line_before_any_fit(lot, tmp_path):
    data = str(lot[0])[:-5] + ".csv"
    jobs = str(tmp_path / "jobs.csv")
    probe = calibrate(tmp_path, "plan,data\n%s,%s\n" % (PLAN, data))
    if "needs the Python module gyrocal.fleet" in probe.stderr:
        pytest.skip("the Python module is not built here (the sanitizer build): " + probe.stderr.strip())
    refused(calibrate(tmp_path, "plan,data\n%s,%s\n" % (PLAN, data)), "gyrocal: %s:1: no column serial" % jobs)
    refused(calibrate(tmp_path, "plan,data,serial\n%s,%s,U1\n%s,%s,\n" % (PLAN, data, PLAN, data)),
            "gyrocal: %s:3: empty serial" % jobs)
    refused(calibrate(tmp_path, "plan,data,serial,colour\n%s,%s,U1,red\n" % (PLAN, data)),
            "gyrocal: %s:1: unknown column 'colour'" % jobs)
    refused(calibrate(tmp_path, "plan,data,serial\n"), "gyrocal: %s: no jobs" % jobs)
    os.remove(jobs)
    refused(calibrate(tmp_path, None), "gyrocal: %s: cannot read the jobs file" % jobs)
    empty = tmp_path / "empty.db"
    empty.write_bytes(b"")
    refused(calibrate(tmp_path, "plan,data,serial\n%s,%s,U1\n" % (PLAN, data), db=empty), "not a fleet database")
    assert empty.read_bytes() == b"" and not (tmp_path / "f.db").exists()


def test_calibrate_without_the_python_module_says_which_and_how(tmp_path):
    import shutil
    (tmp_path / "bin").mkdir()
    alone = tmp_path / "bin" / "gyrocal"  # no python/ beside it
    shutil.copy(BINARY, alone)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    r = calibrate(tmp_path, "plan,data,serial\np.yaml,d.csv,U1\n", env=env, binary=str(alone))
    refused(r, "needs the Python module gyrocal.fleet", "PYTHONPATH")
    assert len(r.stderr.strip().splitlines()) == 1


def test_a_triads_limit_against_a_lot_of_gyros_is_refused_naming_the_line_and_the_unit(lot, tmp_path):
    db = "sqlite:%s" % (tmp_path / "f.db")
    run("fleet", "add", "--db", db, "--lot", "T", *lot[:2])
    limits = tmp_path / "triad_limits.yaml"
    limits.write_text("gyrocal_limits: 1\nlimits:\n  x.bias_deg_h: {max_abs: 10}\n"
                      "decision: {coverage_k: 2, rule: iso14253}\n")
    r = run("fleet", "lot", "--db", db, "--lot", "T", "--limits", limits, "--format", "json", check=False)
    assert r.returncode == 2, r.stdout
    assert "triad_limits.yaml:3" in r.stderr and "names a triad's quantity" in r.stderr, r.stderr
    assert "(unit 'A0" in r.stderr and "sensor gyro)" in r.stderr, r.stderr
