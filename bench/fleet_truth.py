"""The registry against the truth on simulated units (docs/fleet.md,
"Measured"): a lot of 200 units whose bias and eps_K are drawn with a known
process spread, each simulated (gyrocal simulate) and fitted (gyrocal fit),
and 20 of them recalibrated three times a year apart with a known bias
drift. Compares the lot's Cpk interval with the true Cpk of the measured
values (the process spread and the fit's sigma together) and each drift
rate's interval with the true drift.
    GYROCAL_BINARY=build/cli/gyrocal /usr/bin/python3 bench/fleet_truth.py [units]
"""
import json
import math
import os
import random
import subprocess
import sys
import tempfile

import yaml

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BINARY = os.environ["GYROCAL_BINARY"]
PLAN = os.path.join(SOURCE, "testplans", "rate_table_scale_factor.yaml")
NOMINAL = os.path.join(SOURCE, "data", "specs", "table1_fog.yaml")
BIAS_MEAN, BIAS_SPREAD, EPS_MEAN, EPS_SPREAD, DRIFT = 6.0, 1.5, 2000.0, 40.0, 1.0  # deg/h, ppm, deg/h a year
# The plan leaves theta undetermined, so the fitted eps_K (about the table
# axis) carries the cos loss of the nominal's misalignment (theta_x 5,
# theta_y -5 mrad): 1e6 (1 / (cos tx cos ty) - 1) = 25 ppm (docs/fit.md).
COS_LOSS_PPM = 1e6 * (1 / (math.cos(5e-3) * math.cos(-5e-3)) - 1)


def run(*args):
    r = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True)
    assert r.returncode in (0, 1, 3), r.stderr
    return r.stdout


def unit(folder, serial, bias, eps, seed, date, tag=""):
    spec = yaml.safe_load(open(NOMINAL))
    spec["parameters"]["bias_deg_h"]["value"] = bias
    spec["parameters"]["eps_K_ppm"]["value"] = eps
    base = os.path.join(folder, serial + tag)
    open(base + "-truth.yaml", "w").write(yaml.safe_dump(spec))
    run("simulate", "--spec", base + "-truth.yaml", "--plan", PLAN, "--out", base + ".csv", "--seed", seed)
    run("fit", "--plan", PLAN, "--data", base + ".csv", "--out", base + ".yaml", "--serial", serial, "--test-date", date)
    return base + ".yaml"


def main(units):
    rng = random.Random(952)
    with tempfile.TemporaryDirectory() as folder:
        db = os.path.join(folder, "f.db")
        truth = {}
        specs = []
        for i in range(units):
            serial = "L%03d" % i
            truth[serial] = (rng.gauss(BIAS_MEAN, BIAS_SPREAD), rng.gauss(EPS_MEAN, EPS_SPREAD))
            specs.append(unit(folder, serial, *truth[serial], seed=1000 + i, date="2020-01-15"))
        run("fleet", "add", "--db", db, "--lot", "L", *specs)
        limits = os.path.join(folder, "limits.yaml")
        open(limits, "w").write("gyrocal_limits: 1\nlimits:\n  bias_deg_h: {max_abs: 15}\n  eps_K_ppm: {max_abs: 2250}\n")
        lot = json.loads(run("fleet", "lot", "--db", db, "--lot", "L", "--limits", limits, "--format", "json"))
        for p in lot["parameters"]:
            if p["name"] not in ("bias_deg_h", "eps_K_ppm"):
                continue
            spread, mean, limit = ((BIAS_SPREAD, BIAS_MEAN, 15) if p["name"] == "bias_deg_h" else
                                   (EPS_SPREAD, EPS_MEAN + COS_LOSS_PPM, 2250))
            sigma = yaml.safe_load(open(specs[0]))["parameters"][p["name"]]["sigma"]
            sd = math.hypot(spread, sigma)
            cpk = (limit - mean) / (3 * sd)
            lo, hi = p["cpk_ci95"]
            print("%s: n %d, sd %.4g (true %.4g), Cpk %.3f [%.3f, %.3f], true %.3f: %s" % (
                p["name"], p["n"], p["sd"], sd, p["cpk"], lo, hi, cpk, "inside" if lo <= cpk <= hi else "OUTSIDE"))
        inside = 0
        recal = list(truth)[:20]
        for k, serial in enumerate(recal):
            bias = truth[serial][0]
            for year in (1, 2, 3):
                s = unit(folder, serial, bias + DRIFT * year * 365 / 365.25, truth[serial][1], 5000 + 10 * k + year,
                         "%d-01-15" % (2020 + year), tag="-%d" % year)  # in the past: fit refuses a future date
                run("fleet", "add", "--db", db, s)
            h = json.loads(run("fleet", "history", "--db", db, "--serial", serial, "--format", "json"))
            d = next(p for p in h["parameters"] if p["name"] == "bias_deg_h")["drift"]
            inside += abs(d["rate_per_year"] - DRIFT) <= 1.96 * d["sigma_per_year"]
        print("bias drift of %d units, 4 calibrations each: the true %.1f deg/h a year inside rate +/- 1.96 sigma "
              "for %d" % (len(recal), DRIFT, inside))


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 200)
