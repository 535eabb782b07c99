"""gyrocal.allan against allantools' oadev on the same 1e7-sample numpy
array in memory, both with octave taus, alternating runs (medians); and
gyrocal.fit from a DataFrame against `gyrocal fit` on the file.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_allan.py [runs=5]

allantools' oadev is called where it is installed; else its code path for
this call, as bench/allan_baseline.py reproduces it (numpy only)."""
import os
import statistics
import subprocess
import sys
import time

import numpy as np

import gyrocal

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
try:
    import allantools

    def oadev(x, rate):
        return allantools.oadev(x, rate=rate, data_type="freq", taus="octave")[1]
    which = "allantools.oadev"
except ImportError:
    from allan_baseline import oadev_octave as _oadev

    def oadev(x, rate):
        return _oadev(x, rate)[1]
    which = "allantools' oadev code path (bench/allan_baseline.py)"


def timed(f):
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


def main():
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    x = 6.0 + 0.6 * 60 * np.sqrt(100) * np.random.default_rng(1).standard_normal(10_000_000)
    ours, theirs = [], []
    for _ in range(runs):
        ours.append(timed(lambda: gyrocal.allan(x, 100.0)))
        theirs.append(timed(lambda: oadev(x, 100.0)))
    a, b = statistics.median(ours), statistics.median(theirs)
    print("1e7 samples in memory, octave taus, %d alternating runs (medians):" % runs)
    print("  gyrocal.allan %.3f s (deviation, edf, bounds, noise terms, model check)" % a)
    print("  %s %.3f s (deviation only)" % (which, b))
    print("  %.1f times faster" % (b / a))
    root = os.path.dirname(here)
    plan = os.path.join(root, "testplans", "acceptance_campaign.yaml")
    data = os.path.join(root, "data", "campaign", "table1_campaign.csv")
    binary = os.path.join(root, "build", "cli", "gyrocal")
    import pandas as pd
    df = pd.read_csv(data, comment="#")
    py, cli = [], []
    for _ in range(runs):
        py.append(timed(lambda: gyrocal.fit(plan, df)))
        cli.append(timed(lambda: subprocess.run([binary, "fit", "--plan", plan, "--data", data, "--out", "/tmp/gyrocal_bench_fit.yaml"],
                                                capture_output=True, check=True)))
    print("acceptance campaign (%d rows): gyrocal.fit from a DataFrame %.3f s, gyrocal fit on the file %.3f s"
          % (len(df), statistics.median(py), statistics.median(cli)))


if __name__ == "__main__":
    main()
