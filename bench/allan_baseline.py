"""The baseline of bench/allan_speed.sh: pandas.read_csv, then allantools'
oadev(data, rate, data_type="freq", taus="octave") on the rate column.

Where allantools is installed it is called. Where it is not (it cannot be
installed on an offline machine), its code path for that call is run as
allantools' source has it (frequency2phase, tau_generator for "octave",
calc_adev_phase with stride 1, remove_small_ns), which is numpy only:

    python3 bench/allan_baseline.py FILE.csv
"""
import sys
import time

import numpy as np
import pandas as pd


def oadev_octave(freqdata, rate):
    """allantools.oadev(freqdata, rate, data_type="freq", taus="octave")."""
    # frequency2phase: leading and trailing NaNs trimmed, mean removed,
    # cumulative sum, a leading zero.
    dt = 1.0 / float(rate)
    first = 0
    while first < len(freqdata) and np.isnan(freqdata[first]):
        first += 1
    last = len(freqdata)
    while last > first + 1 and np.isnan(freqdata[last - 1]):
        last -= 1
    freqdata = freqdata[first:last]
    freqdata = freqdata - np.nanmean(freqdata)
    phase = np.insert(np.cumsum(freqdata) * dt, 0, 0)
    # tau_generator(phase, rate, "octave").
    maxn = np.floor(np.log2(len(phase)))
    taus = (1.0 / rate) * np.logspace(0, int(maxn), int(maxn + 1), base=2.0)
    valid = (taus < (1 / float(rate)) * float(len(phase))) & (taus > 0)
    m = np.floor(taus[valid] * rate)
    m = np.unique(m[m != 0])
    out = []
    for mj in m:
        # calc_adev_phase(phase, rate, mj, stride=1).
        mj = int(mj)
        d2 = phase[2 * mj::1]
        d1 = phase[1 * mj::1]
        d0 = phase[::1]
        n = min(len(d0), len(d1), len(d2))
        if n == 0:
            n = 1
        v_arr = d2[:n] - 2 * d1[:n] + d0[:n]
        s = np.sum(v_arr * v_arr)
        dev = np.sqrt(s / (2.0 * n)) / mj * rate
        if n > 1:  # remove_small_ns
            out.append((mj / rate, dev, dev / np.sqrt(n), n))
    return out


def main():
    t0 = time.perf_counter()
    df = pd.read_csv(sys.argv[1])
    t1 = time.perf_counter()
    rate = 1.0 / (df["time_s"].iloc[1] - df["time_s"].iloc[0])
    y = df["rate_deg_h"].to_numpy()
    try:
        import allantools
        taus, devs, _, _ = allantools.oadev(y, rate=rate, data_type="freq", taus="octave")
        how, first, count = "allantools.oadev", devs[0], len(devs)
    except ImportError:
        out = oadev_octave(y, rate)
        how, first, count = "allantools' oadev code path (allantools not installed)", out[0][1], len(out)
    t2 = time.perf_counter()
    print(f"pandas.read_csv {t1 - t0:.2f} s, {how} {t2 - t1:.2f} s, {t2 - t0:.2f} s in all; "
          f"adev(tau0) {first:.6f}, {count} taus")


if __name__ == "__main__":
    main()
