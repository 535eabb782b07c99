"""gyrocal: IEEE Std 952 gyro calibration in Python.

The same library as the gyrocal program, called in memory: the one Allan
analysis (outlier scan, clipping, the noise terms, the model against the
data), the campaign fit, plan check, acceptance, simulation, compensation,
and the spec files. Units are in the names (tau_s, rate_deg_h); every spec is
a dict in the form of the spec file (docs/formats.md). Errors raise
gyrocal.Error with the program's message.

    import gyrocal, numpy as np
    a = gyrocal.allan(rate_deg_h, sample_rate_hz=100)
    a.tau_s, a.adev, a.terms["N_deg_rt_h"]
    spec = gyrocal.fit("plan.yaml", df)          # df: a pandas DataFrame
    rows = gyrocal.accept(spec, "limits.yaml")
"""

import json
import os
import tempfile

from . import _gyrocal

Error = _gyrocal.Error

__all__ = ["Error", "AllanResult", "allan", "fit", "plan_check", "simulate", "compensate", "accept",
           "read_spec", "write_spec"]


class AllanResult:
    """The Allan analysis of a rate series.

    tau_s, adev, adev_lo, adev_hi (68% bounds), edf, clusters: numpy arrays,
    adev in the series' unit. terms: the noise terms in the form of the
    spec's noise section. check: the model against the data (missed taus,
    chi2_per_dof, the table). notes and warnings: what the analysis says of
    the data (outliers, clipping, misfit, an alternative model)."""

    def __init__(self, d):
        for key in ("tau_s", "adev", "adev_lo", "adev_hi", "edf", "clusters"):
            setattr(self, key, d[key])
        self.terms = json.loads(d["spec_json"])["noise"]
        self.check = {"missed": d["missed"], "chi2_per_dof": d["chi2_per_dof"], "table": d["check_table"]}
        self.notes = list(d["notes"])
        self.warnings = list(d["warnings"])
        self.outliers = d["outliers"]

    def __repr__(self):
        shown = {k: v.get("value") for k, v in self.terms.items() if "sigma" in v}
        return "AllanResult(%d taus, terms %s)" % (len(self.tau_s), shown)


def allan(rate, sample_rate_hz, taus="octave", unit="deg_h", clip_outliers=None, tau_min_s=None, threads=2,
          progress=None):
    """Allan deviation of a static rate series and its IEEE 952 noise terms.

    rate: 1-D numpy array (float64 and contiguous: read in place, not
    copied; the analysis keeps one work buffer of its own, the phase). A NaN
    or an infinity raises gyrocal.Error naming the sample.
    sample_rate_hz: Hz. taus: "octave", "decade", "all" or a list of taus in
    seconds. unit: the rate's, "deg_h", "deg_s" or "rad_s". clip_outliers: K,
    to set samples beyond K robust sigmas of their block's line to the line.
    tau_min_s: fit the terms from this tau up. progress: see below. Returns
    an AllanResult.

    Long work: every call here that computes takes progress=f, called as
    f(stage, fraction) (fraction of the stage, 0 to 1) at most ten times a
    second and at each stage's end; Ctrl-C stops any of them with
    KeyboardInterrupt. The GIL is released while the library computes."""
    return AllanResult(_gyrocal.allan(rate, float(sample_rate_hz), taus, unit, clip_outliers, tau_min_s, int(threads),
                                      progress))


class _Files:
    """Paths for inputs given as paths, dicts, DataFrames or dicts of arrays
    (written to a temporary folder, removed afterwards)."""

    def __init__(self):
        self._dir = tempfile.TemporaryDirectory(prefix="gyrocal_")
        self._n = 0

    def _name(self, ext):
        self._n += 1
        return os.path.join(self._dir.name, "in%d.%s" % (self._n, ext))

    def doc(self, x):
        if isinstance(x, (str, os.PathLike)):
            return os.fspath(x)
        path = self._name("json")  # JSON is YAML: the readers take it with its line numbers
        with open(path, "w") as f:
            json.dump(x, f)
        return path

    def data(self, x):
        if isinstance(x, (str, os.PathLike)):
            return os.fspath(x)
        # A DataFrame or a dict of arrays with the canonical columns, written
        # with each number exact (shortest round trip) for the program's reader.
        path = self._name("csv")
        names = [str(c) for c in x.keys()]
        _gyrocal.write_columns_csv(path, names, [_column(x[c]) for c in x.keys()])
        return path

    def out(self, ext):
        return self._name(ext)

    def close(self):
        self._dir.cleanup()


def _column(values):
    """A column as numbers (a float64 array, read in place when it is one)
    or, for text such as the station, a list of str."""
    import numpy as np
    a = values.to_numpy() if hasattr(values, "to_numpy") else np.asarray(values)
    if a.dtype.kind in "biuf":
        return a
    return [str(v) for v in a]


def _with_files(work):
    files = _Files()
    try:
        return work(files)
    finally:
        files.close()


def fit(plan, data, nominal=None, clip_outliers=None, exclude=(), all_terms=False, progress=None):
    """Fits the IEEE 952 model to a campaign, as `gyrocal fit` does.

    plan, nominal: a path or a dict in the file's form. data: a path, a
    pandas DataFrame or a dict of numpy arrays with the canonical columns
    (time_s, station, rate_deg_h or another output column, temp_C), or a list
    of them for several runs. clip_outliers: K (--clip-outliers). exclude:
    "ID" or "ID:T0-T1" strings (--exclude). Returns the spec as a dict. A
    triad's plan (sensor: triad) takes data with rate_x_..., rate_y_...,
    rate_z_... columns and returns the triad's spec (axes, inter-axis angles);
    its nominal may be a triad's spec or one gyro's for all three. An IMU's
    plan without a table (sensor: imu, docs/imu.md) takes one session with
    time_s, acc_x_<u>.. and rate_x_<u>.. columns and returns the triad's spec
    with its `accelerometer` and `imu_session` sections. progress: as for
    allan (stages "reading <file>" and "fit")."""
    def work(files):
        runs = data if isinstance(data, (list, tuple)) else [data]
        out = _gyrocal.fit(files.doc(plan), [files.data(d) for d in runs],
                           files.doc(nominal) if nominal is not None else "", clip_outliers, list(exclude),
                           bool(all_terms), progress)
        if not out["converged"]:
            raise Error(out["failed"])
        return json.loads(out["spec_json"])
    return _with_files(work)


def plan_check(plan, spec, progress=None):
    """The 1-sigma a plan will give each parameter of a gyro like `spec`: a
    dict by parameter key of {sigma, sigma_all_terms, fixed, undetermined}
    (a triad's plan: one such dict per gyro, "x", "y", "z"). An IMU
    session's plan (sensor: imu) is simulated from the nominal and fitted,
    as `gyrocal plan check` does: {"at_plan": ..., "by_poses": [...],
    "acc_noise_m_s2"}, each entry the rms sigmas by axis (acc_scale_ppm,
    acc_bias_m_s2, acc_angle_mrad, gyro_eps_K_ppm, gyro_ia_mrad,
    gyro_bias_deg_h, gyro_g_deg_h_per_g) with its poses and session_s.
    progress: as for allan."""
    return _with_files(lambda files: _gyrocal.plan_check(files.doc(plan), files.doc(spec), progress))


def simulate(spec, plan, seed=0, output="rate_deg_h", progress=None):
    """A run of the gyro of `spec` over `plan`: a dict of numpy arrays
    time_s, station (a list), the output column, temp_C. progress: as for
    allan (stage "simulate")."""
    return _with_files(lambda files: _gyrocal.simulate(files.doc(spec), files.doc(plan), int(seed), output, progress))


def compensate(spec, data, plan=None, progress=None):
    """The data compensated with the spec, as `gyrocal compensate` writes it:
    a dict of the output file's columns (numpy arrays; station as a list).
    plan: the stations' specific force, which a spec with g-terms needs. A
    triad's spec gives the rates in unit axes (rate_x_..., rate_y_..., rate_z_...);
    an IMU's spec (docs/imu.md) gives acc_x_m_s2.. and rate_x_deg_s.. in the
    accelerometers' frame. progress: as for allan (stage "compensate")."""
    def work(files):
        out = files.out("csv")
        _gyrocal.compensate(files.doc(spec), files.data(data), out, files.doc(plan) if plan is not None else "",
                            progress)
        return _read_columns(out)
    return _with_files(work)


def _read_columns(path):
    """A CSV the library wrote, as numpy arrays by column (station: a list of
    str); every number read back exactly."""
    import numpy as np
    try:
        import pandas as pd
    except ImportError:
        pd = None
    if pd is not None:
        frame = pd.read_csv(path, comment="#", float_precision="round_trip", dtype={"station": str},
                            keep_default_na=False)
        return {c: ([str(v) for v in frame[c]] if c == "station" else frame[c].to_numpy(dtype=float))
                for c in frame.columns}
    with open(path) as f:
        lines = [l.rstrip("\n") for l in f if not l.startswith("#")]
    header = lines[0].split(",")
    rows = [l.split(",") for l in lines[1:]]
    return {h: ([r[i] for r in rows] if h == "station" else np.array([float(r[i]) for r in rows]))
            for i, h in enumerate(header)}


def accept(spec, limits):
    """The acceptance verdicts of a spec against a limits file: a list of
    dicts, one per limit (key, limit, value, sigma, probability_outside,
    verdict, basis), then {"key": "overall", "verdict": ...}."""
    return _with_files(lambda files: _gyrocal.accept(files.doc(spec), files.doc(limits)))


def read_spec(path):
    """The spec file at path as a dict (its JSON form)."""
    return json.loads(_gyrocal.read_spec_json(os.fspath(path)))


def write_spec(spec, path, format=None):
    """Writes a spec dict to path (YAML, or JSON for a .json path or
    format="json"), atomically, after reading it back as gyrocal does: a dict
    gyrocal would not read raises Error and writes nothing."""
    fmt = format or ("json" if os.fspath(path).endswith(".json") else "yaml")
    return _with_files(lambda files: _gyrocal.write_spec_file(files.doc(spec), os.fspath(path), fmt))
