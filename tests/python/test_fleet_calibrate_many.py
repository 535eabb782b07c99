"""gyrocal.fleet.calibrate_many on a 2-worker dask LocalCluster: each job's
spec into the registry, a failing job recorded without stopping the others,
the same jobs run again adding no row."""
import os
import sqlite3
import subprocess

import pytest

distributed = pytest.importorskip("distributed", reason="dask.distributed is not installed (python3-distributed)")

from gyrocal import fleet  # noqa: E402

SOURCE = os.environ["GYROCAL_SOURCE_DIR"]
BINARY = os.environ["GYROCAL_BINARY"]
PLAN = os.path.join(SOURCE, "testplans", "rate_table_scale_factor.yaml")
NOMINAL = os.path.join(SOURCE, "data", "specs", "table1_fog.yaml")


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def campaigns(folder, n):
    jobs = []
    for i in range(n):
        data = folder / ("u%d.csv" % i)
        subprocess.run([BINARY, "simulate", "--spec", NOMINAL, "--plan", PLAN, "--out", str(data), "--seed", str(i)],
                       check=True, capture_output=True)
        jobs.append({"plan": PLAN, "data": str(data), "serial": "C%02d" % i, "lot": "L1", "test_date": "2025-06-01"})
    return jobs


def test_jobs_go_to_the_registry_a_failure_is_recorded_and_a_rerun_adds_nothing(tmp_path, client):
    jobs = campaigns(tmp_path, 4)
    jobs.insert(2, {"plan": PLAN, "data": str(tmp_path / "missing.csv"), "serial": "BAD", "lot": "L1"})
    db = "sqlite:%s" % (tmp_path / "f.db")
    results = fleet.calibrate_many(jobs, db=db, client=client, progress=False)
    assert [r["status"] for r in results] == ["added", "added", "failed", "added", "added"]
    assert "missing.csv" in results[2]["message"]
    with sqlite3.connect(tmp_path / "f.db") as c:
        assert sorted(s for (s,) in c.execute("SELECT serial FROM units")) == ["C00", "C01", "C02", "C03"]
        assert c.execute("SELECT serial, error LIKE '%missing.csv%' FROM failed_jobs").fetchall() == [("BAD", 1)]
    again = fleet.calibrate_many(jobs[:2], db=db, client=client, progress=False)
    assert [r["status"] for r in again] == ["already registered"] * 2
    with sqlite3.connect(tmp_path / "f.db") as c:
        assert c.execute("SELECT count(*) FROM calibrations").fetchone() == (4,)
    # Each registered spec is the fit of its job's data (the fit's own output).
    listing = subprocess.run([BINARY, "fleet", "list", "--db", db, "--lot", "L1"], capture_output=True, text=True)
    assert listing.stdout.count(" gyro ") == 4 and "failed job: BAD" in listing.stdout


def test_a_dataframe_of_jobs_and_bad_jobs_refused_before_any_work(tmp_path, client):
    pandas = pytest.importorskip("pandas")
    jobs = campaigns(tmp_path, 2)
    db = "sqlite:%s" % (tmp_path / "f.db")
    with pytest.raises(ValueError, match="job 1: no serial"):
        fleet.calibrate_many([jobs[0], {"plan": PLAN, "data": jobs[1]["data"]}], db=db, client=client)
    assert not (tmp_path / "f.db").exists()
    results = fleet.calibrate_many(pandas.DataFrame(jobs), db=db, client=client, progress=False)
    assert [r["status"] for r in results] == ["added", "added"]


def test_the_jobs_csv_command(tmp_path):
    jobs = campaigns(tmp_path, 2)
    csv = tmp_path / "jobs.csv"
    csv.write_text("plan,data,serial,lot\n" + "".join("%s,%s,%s,%s\n" % (j["plan"], j["data"], j["serial"], j["lot"])
                                                     for j in jobs))
    db = tmp_path / "f.db"
    r = subprocess.run(["/usr/bin/python3", "-m", "gyrocal.fleet", "calibrate", "--jobs", str(csv), "--db",
                        "sqlite:%s" % db, "--workers", "2"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    with sqlite3.connect(db) as c:
        assert c.execute("SELECT count(*) FROM calibrations").fetchone() == (2,)


def test_gyrocal_fleet_calibrate_runs_the_same(tmp_path):
    jobs = campaigns(tmp_path, 2)
    csv = tmp_path / "jobs.csv"
    csv.write_text("plan,data,serial,lot\n" + "".join("%s,%s,%s,%s\n" % (j["plan"], j["data"], j["serial"], j["lot"])
                                                     for j in jobs) + "%s,%s,NODATA,L1\n" % (PLAN, tmp_path / "no.csv"))
    db = tmp_path / "f.db"
    env = {k: v for k, v in os.environ.items() if k != "GYROCAL_BINARY"}  # the program names itself
    r = subprocess.run([BINARY, "fleet", "calibrate", "--jobs", str(csv), "--db", "sqlite:%s" % db, "--workers", "2"],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 1 and "failed: NODATA" in r.stderr, r.stderr  # one job failed, the others registered
    with sqlite3.connect(db) as c:
        assert c.execute("SELECT count(*) FROM calibrations").fetchone() == (2,)
        assert c.execute("SELECT serial FROM failed_jobs").fetchall() == [("NODATA",)]
    r = subprocess.run([BINARY, "fleet", "calibrate", "--jobs", str(csv), "--db", "sqlite:%s" % db, "--workers", "0"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "--workers 0" in r.stderr


def test_a_worker_killed_mid_job_has_the_job_rerun_and_one_row(tmp_path, client):
    jobs = campaigns(tmp_path, 3)
    marker = tmp_path / "killed"
    # The program, except that the first fit of C01 kills its worker (the
    # fit's parent process) halfway: Dask must rerun that job elsewhere.
    wrapper = tmp_path / "gyrocal"
    wrapper.write_text("#!/bin/sh\n"
                       "case \"$*\" in *'--serial C01'*)\n"
                       "  if [ \"$1\" = fit ] && [ ! -e '%s' ]; then touch '%s'; kill -9 $PPID; exit 1; fi;;\n"
                       "esac\nexec '%s' \"$@\"\n" % (marker, marker, BINARY))
    wrapper.chmod(0o755)
    db = "sqlite:%s" % (tmp_path / "f.db")
    results = fleet.calibrate_many(jobs, db=db, client=client, binary=str(wrapper), progress=False)
    assert marker.exists()  # the worker was killed
    assert [r["status"] for r in results] == ["added"] * 3
    with sqlite3.connect(tmp_path / "f.db") as c:
        assert c.execute("SELECT serial, count(*) FROM units JOIN calibrations ON unit_id = units.id "
                         "GROUP BY serial ORDER BY serial").fetchall() == [("C00", 1), ("C01", 1), ("C02", 1)]
    client.wait_for_workers(2, timeout=60)  # the nanny brings it back for the other tests


def test_an_unopenable_registry_before_any_fit_a_fixed_failure_cleared_and_a_nominal_column(tmp_path, client, capfd):
    jobs = campaigns(tmp_path, 1)
    notdb = tmp_path / "notdb.csv"
    notdb.write_text("time_s,rate_deg_h\n")
    with pytest.raises(ValueError, match="not a fleet database"):  # it ran every fit, then raised CalledProcessError
        fleet.calibrate_many(jobs, db="sqlite:%s" % notdb, client=client, progress=False)
    assert notdb.read_text() == "time_s,rate_deg_h\n"
    db = "sqlite:%s" % (tmp_path / "f.db")
    late = {"plan": PLAN, "data": str(tmp_path / "late.csv"), "serial": "LATE", "nominal": NOMINAL}
    assert [r["status"] for r in fleet.calibrate_many([late], db=db, client=client, progress=False)] == ["failed"]
    subprocess.run([BINARY, "simulate", "--spec", NOMINAL, "--plan", PLAN, "--out", late["data"], "--seed", "9"],
                   check=True, capture_output=True)
    assert [r["status"] for r in fleet.calibrate_many([late], db=db, client=client)] == ["added"]
    assert "calibrate_many" not in capfd.readouterr().err  # no terminal: no progress
    listing = subprocess.run([BINARY, "fleet", "list", "--db", db], capture_output=True, text=True).stdout
    assert "LATE" in listing and "failed job" not in listing, listing
    with sqlite3.connect(tmp_path / "f.db") as c:
        (spec,) = c.execute("SELECT spec FROM calibrations").fetchone()
    assert ("nominal: " + NOMINAL).encode() in spec
