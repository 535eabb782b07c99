"""The fleet's speed (docs/fleet.md, "Measured"):
  - calibrate_many of 32 small campaigns on a 2-worker LocalCluster against
    the same fits and adds one after another: the speed-up and the
    overhead per job;
  - fleet add and fleet lot on a lot of 10,000 units (copies of one fitted
    spec, each with its own serial and bias value).
    GYROCAL_BINARY=build/cli/gyrocal PYTHONPATH=build/python /usr/bin/python3 bench/fleet_speed.py [units]
    GYROCAL_BINARY=build/cli/gyrocal /usr/bin/python3 bench/fleet_speed.py --make-lot FOLDER [units]
"""
import os
import re
import subprocess
import sys
import tempfile
import time

import yaml

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BINARY = os.environ["GYROCAL_BINARY"]
PLAN = os.path.join(SOURCE, "testplans", "rate_table_scale_factor.yaml")
NOMINAL = os.path.join(SOURCE, "data", "specs", "table1_fog.yaml")


def run(*args):
    subprocess.run([BINARY, *map(str, args)], check=True, capture_output=True)


def calibrate_speed(folder, n=32):
    from distributed import Client, LocalCluster
    from gyrocal.fleet import calibrate_many
    jobs = []
    for i in range(n):
        data = os.path.join(folder, "c%d.csv" % i)
        run("simulate", "--spec", NOMINAL, "--plan", PLAN, "--out", data, "--seed", i)
        jobs.append({"plan": PLAN, "data": data, "serial": "S%03d" % i, "lot": "B"})
    t = time.perf_counter()
    for j in jobs:
        spec = os.path.join(folder, j["serial"] + ".yaml")
        run("fit", "--plan", PLAN, "--data", j["data"], "--out", spec, "--serial", j["serial"])
        run("fleet", "add", "--db", os.path.join(folder, "serial.db"), "--lot", "B", spec)
    serial_s = time.perf_counter() - t
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(cluster)
    t = time.perf_counter()
    results = calibrate_many(jobs, db="sqlite:" + os.path.join(folder, "dask.db"), client=client, progress=False)
    dask_s = time.perf_counter() - t
    client.close()
    cluster.close()
    assert all(r["status"] == "added" for r in results)
    print("calibrate_many, %d campaigns: one after another %.2f s (%.0f ms a job), 2-worker LocalCluster %.2f s "
          "(%.0f ms a job): speed-up %.2f" % (n, serial_s, 1e3 * serial_s / n, dask_s, 1e3 * dask_s / n,
                                              serial_s / dask_s))


def make_lot(folder, units):
    """A registry of `units` units in lot BIG (folder/lot.db) and its limits
    (folder/limits.yaml); the seconds fleet add took."""
    spec = os.path.join(folder, "one.yaml")
    data = os.path.join(folder, "one.csv")
    run("simulate", "--spec", NOMINAL, "--plan", PLAN, "--out", data, "--seed", 1)
    run("fit", "--plan", PLAN, "--data", data, "--out", spec, "--serial", "U0")
    text = open(spec).read()
    bias = yaml.safe_load(text)["parameters"]["bias_deg_h"]["value"]
    paths = []
    for i in range(units):
        p = os.path.join(folder, "u%05d.yaml" % i)
        with open(p, "w") as f:
            # One log is one unit's (the registry refuses one under two serials): each its own data hash.
            unit = re.sub(r"(?m)^(\s+)sha256: [0-9a-f]{64}$", lambda m: m.group(1) + "sha256: '%064x'" % (i + 1), text)
            f.write(unit.replace("serial: U0", "serial: U%05d" % i).replace(repr(bias), repr(bias + (i % 97) * 0.01), 1))
        paths.append(p)
    limits = os.path.join(folder, "limits.yaml")
    open(limits, "w").write("gyrocal_limits: 1\nlimits:\n  bias_deg_h: {max_abs: 15}\n  eps_K_ppm: {max_abs: 2500}\n")
    db = os.path.join(folder, "lot.db")
    t = time.perf_counter()
    for start in range(0, units, 1000):
        run("fleet", "add", "--db", db, "--lot", "BIG", *paths[start:start + 1000])
    for p in paths:
        os.remove(p)
    return db, limits, time.perf_counter() - t


def lot_speed(folder, units):
    db, limits, add_s = make_lot(folder, units)
    times = []
    for _ in range(2):
        t = time.perf_counter()
        subprocess.run([BINARY, "fleet", "lot", "--db", db, "--lot", "BIG", "--limits", limits, "--format", "json"],
                       check=True, capture_output=True)
        times.append(time.perf_counter() - t)
    print("fleet add of %d specs: %.1f s (%.2f ms a spec); fleet lot on them: %.2f s, again %.2f s"
          % (units, add_s, 1e3 * add_s / units, times[0], times[1]))


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--make-lot":
        # bench/fleet_speed.py --make-lot FOLDER [units]: the registry alone, kept, for timing `fleet lot` the
        # first time from outside: each run on a fresh copy (cp FOLDER/lot.db FOLDER/run.db), which holds no
        # recorded acceptances.
        os.makedirs(sys.argv[2], exist_ok=True)
        db, limits, add_s = make_lot(sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 10000)
        print("%s and %s made (fleet add %.1f s); fleet lot the first time:\n  cp %s %s/run.db && %s fleet lot "
              "--db %s/run.db --lot BIG --limits %s --format json"
              % (db, limits, add_s, db, sys.argv[2], BINARY, sys.argv[2], limits))
        sys.exit(0)
    units = int(sys.argv[1]) if len(sys.argv) > 1 else 10000
    with tempfile.TemporaryDirectory() as folder:
        calibrate_speed(folder)
    with tempfile.TemporaryDirectory() as folder:
        lot_speed(folder, units)
