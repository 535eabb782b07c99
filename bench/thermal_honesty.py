#!/usr/bin/env python3
"""Honesty of the thermal hysteresis figure and of the fitted bias curve's
sigma over many seeds (results in docs/validation.md, "Thermal figures").

testplans/thermal_ramp.yaml (5 to 45 degC and back at 1 degC/min) simulated
with data/specs/all_terms_fog.yaml and fitted against its noise (a nominal
with the truth's noise terms and an ideal gyro), so the noise model is the
truth's. For each seed: the spec's thermal_hysteresis.measured_deg_h, and
the bias curve at 45 degC as `gyrocal accept` judges it (a limit over
[44.99, 45] degC, whose worst point is 45 or within 0.01 degC of it).
Prints the mean and the scatter of each beside the mean reported sigma.

Usage: bench/thermal_honesty.py [BUILD] [SEEDS]
"""
import os
import re
import statistics
import subprocess
import sys
import tempfile

import yaml

src = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
build = sys.argv[1] if len(sys.argv) > 1 else os.path.join(src, "build")
seeds = int(sys.argv[2]) if len(sys.argv) > 2 else 100
gyrocal = os.path.join(build, "cli", "gyrocal")
plan = os.path.join(src, "testplans", "thermal_ramp.yaml")
truth = os.path.join(src, "data", "specs", "all_terms_fog.yaml")


def run(*args):
    subprocess.run([gyrocal, *args], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


with tempfile.TemporaryDirectory() as d:
    t = yaml.safe_load(open(truth))
    nominal = {"gyrocal_spec": 1, "T_ref_C": t["T_ref_C"], "full_scale_deg_s": t["full_scale_deg_s"],
               "parameters": {k: {"value": 0.0} for k in t["parameters"]}, "noise": t["noise"]}
    yaml.safe_dump(nominal, open(os.path.join(d, "nominal.yaml"), "w"))
    open(os.path.join(d, "limits.yaml"), "w").write(
        "gyrocal_limits: 1\nlimits:\n  bias_over_temperature_deg_h: {max_abs: 1000, T_range_C: [44.99, 45]}\n"
        "decision: {on_warning: report}\n")
    h, hs, b, bs = [], [], [], []
    for seed in range(1, seeds + 1):
        run("simulate", "--spec", truth, "--plan", plan, "--out", os.path.join(d, "d.csv"), "--seed", str(seed))
        spec = os.path.join(d, "s.yaml")
        # Every temperature term kept (--free), so the curve's covariance is the fit's.
        run("fit", "--plan", plan, "--data", os.path.join(d, "d.csv"), "--nominal", os.path.join(d, "nominal.yaml"),
            "--free", "bias_T1_deg_h_per_C", "--free", "bias_T2_deg_h_per_C2", "--free", "bias_Tdot_deg_h_per_C_min",
            "--out", spec)
        s = yaml.safe_load(open(spec))
        m = s["thermal_hysteresis"]["measured_deg_h"]
        h.append(m["value"])
        hs.append(m["sigma"])
        out = subprocess.run([gyrocal, "accept", "--spec", spec, "--limits", os.path.join(d, "limits.yaml"),
                              "--report", os.path.join(d, "r.md")], stdout=subprocess.PIPE, text=True).stdout
        row = open(os.path.join(d, "r.md")).read()
        # The row after its key: limit, value, 1-sigma (rounded to the sigma,
        # two digits of it: fine for a scatter).
        line = re.search(r"\| `?bias_over_temperature_deg_h`? \|(.*)\n", row).group(1)
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line)]  # "\|x\|" in the limit's text is escaped
        b.append(float(cells[1]))
        bs.append(float(cells[2]))
    true_h = 2 * 0.8 / 1.002  # 2 D_Tdot |dT/dt|, in output units (eps_K 2000 ppm undetermined, held at 0)
    print(f"seeds {seeds}")
    print(f"hysteresis: mean {statistics.mean(h):.4f} (true {true_h:.4f}) scatter {statistics.stdev(h):.4f} "
          f"mean sigma {statistics.mean(hs):.4f}; |error| < 2 sigma in "
          f"{sum(abs(x - true_h) < 2 * s for x, s in zip(h, hs))}/{seeds}")
    d45 = 45 - 25
    true_b = (6.0 + 0.03 * d45 - 0.002 * d45 ** 2) / 1.002
    print(f"bias at 45 degC: mean {statistics.mean(b):.4f} (true {true_b:.4f}) scatter {statistics.stdev(b):.4f} "
          f"mean sigma {statistics.mean(bs):.4f}; |error| < 2 sigma in "
          f"{sum(abs(x - true_b) < 2 * s for x, s in zip(b, bs))}/{seeds}")
