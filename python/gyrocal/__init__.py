"""gyrocal: IEEE Std 952 gyro calibration in Python.

The same library as the gyrocal program, called in this process (no
program started): the one Allan analysis (outlier scan, clipping, the noise
terms, the model against the data), the campaign fit, plan check,
acceptance, simulation, compensation, and the spec files. allan works on
the arrays in memory; the other calls read files, so a DataFrame, a dict of
arrays or a spec or plan given as a dict is written to a temporary folder
first (each number to its last digit) and read by the program's own reader,
with its checks; the folder is removed afterwards. Units are in the names (tau_s, rate_deg_h); every spec is
a dict in the form of the spec file (docs/formats.md). Errors raise
gyrocal.Error with the program's message.

    import gyrocal, numpy as np
    a = gyrocal.allan(rate_deg_h, sample_rate_hz=100)
    a.tau_s, a.adev, a.terms["N_deg_rt_h"]
    spec = gyrocal.fit("plan.yaml", df)          # df: a pandas DataFrame
    rows = gyrocal.accept(spec, "limits.yaml")
"""

import collections.abc
import json
import numbers
import os
import re
import tempfile
import warnings

from . import _gyrocal

Error = _gyrocal.Error

__all__ = ["Error", "AllanResult", "allan", "fit", "plan_check", "plan_design", "simulate", "compensate", "accept",
           "read_spec", "write_spec"]


# Arguments: their types are checked here, before any work (TypeError
# naming the argument); their values by the library (gyrocal.Error).

def _error(message, problem=None, row=None, column=None):
    """A gyrocal.Error raised here, with the attributes the library's have."""
    e = Error(message)
    e.problem = message if problem is None else problem
    e.row, e.column = row, column
    return e


def _type_error(name, want, x):
    return TypeError("%s: expected %s, not %s" % (name, want, type(x).__name__))


def _real(x, name, optional=False):
    if x is None and optional:
        return None
    if isinstance(x, numbers.Real) and not isinstance(x, bool):
        return float(x)
    raise _type_error(name, "a number" + (" or None" if optional else ""), x)


def _integer(x, name):
    if isinstance(x, numbers.Integral) and not isinstance(x, bool):
        return int(x)
    raise _type_error(name, "an integer", x)


def _text(x, name):
    if isinstance(x, str):
        return x
    raise _type_error(name, "a str", x)


def _flag(x, name):
    import numpy as np
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    raise _type_error(name, "True or False", x)


def _progress(x):
    if x is None or callable(x):
        return x
    raise _type_error("progress", "a callable f(stage, fraction) or None", x)


def _path(x, name):
    if isinstance(x, (str, os.PathLike)):
        path = os.fspath(x)
        if isinstance(path, str):
            # The file system ends a name at a NUL: "a\0b" would open "a".
            if "\0" in path:
                raise _error("%s: the path %r holds a NUL character" % (name, path))
            return path
    raise _type_error(name, "a path (str or os.PathLike)", x)


def _is_frame(x):
    return hasattr(x, "columns") and hasattr(x, "iloc") and hasattr(x, "items")


def _is_data(x):
    return isinstance(x, (str, os.PathLike, collections.abc.Mapping)) or _is_frame(x)


_DATA = "a path, a DataFrame or a dict of arrays"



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
        self.terms = d["terms"]
        self.check = {"missed": d["missed"], "chi2_per_dof": d["chi2_per_dof"], "table": d["check_table"]}
        self.notes = list(d["notes"])
        self.warnings = list(d["warnings"])
        self.outliers = d["outliers"]

    def __repr__(self):
        shown = {k: v.get("value") for k, v in self.terms.items() if "sigma" in v}
        return "AllanResult(%d taus, terms %s)" % (len(self.tau_s), shown)


def _rate(rate):
    import numpy as np
    a = np.asarray(rate)  # an ndarray itself: no copy
    if a.dtype.kind not in "iuf":
        raise _type_error("rate", "an array of numbers", rate)
    return a


def _taus(taus):
    if isinstance(taus, str):
        return taus
    if isinstance(taus, (str, bytes, collections.abc.Mapping)) or not isinstance(taus, collections.abc.Iterable):
        raise _type_error("taus", '"octave", "decade", "all" or a sequence of seconds', taus)
    return [_real(t, "taus") for t in taus]


def allan(rate, sample_rate_hz, taus="octave", unit="deg_h", clip_outliers=None, tau_min_s=None, threads=2,
          progress=None):
    """Allan deviation of a static rate series and its IEEE 952 noise terms.

    rate: 1-D numpy array (float64 and contiguous: read in place, not
    copied; the analysis keeps one work buffer of its own, the phase). A NaN
    or an infinity raises gyrocal.Error naming the sample; a series too short
    for two fitted taus is refused.
    sample_rate_hz: Hz. taus: "octave", "decade", "all" or a list of taus in
    seconds. unit: the rate's, "deg_h", "deg_s" or "rad_s". clip_outliers: K,
    to set samples beyond K robust sigmas of their block's line to the line.
    tau_min_s: fit the terms from this tau up. progress: see below. Returns
    an AllanResult.

    Long work: every call here that computes takes progress=f, called as
    f(stage, fraction) (fraction of the stage, 0 to 1) at most ten times a
    second and at each stage's end; Ctrl-C stops any of them with
    KeyboardInterrupt. The GIL is released while the library computes."""
    return AllanResult(_gyrocal.allan(_rate(rate), _real(sample_rate_hz, "sample_rate_hz"), _taus(taus),
                                      _text(unit, "unit"), _real(clip_outliers, "clip_outliers", True),
                                      _real(tau_min_s, "tau_min_s", True), _integer(threads, "threads"),
                                      _progress(progress)))


def _json_number(x):
    import numpy as np
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    raise TypeError("%s is not a number, text, list or dict" % type(x).__name__)


class _Files:
    """Paths for inputs given as paths, dicts, DataFrames or dicts of arrays
    (written to a temporary folder, removed afterwards), and what each
    temporary is to the user ("data[1]", "plan (a dict)"), so that errors
    name the user's argument, row and column instead."""

    def __init__(self):
        self._dir = tempfile.TemporaryDirectory(prefix="gyrocal_")
        self._n = 0
        self.names = {}   # temporary path -> (the user's name for it, is it data, the frame's index or None)

    def _name(self, ext):
        self._n += 1
        return os.path.join(self._dir.name, "in%d.%s" % (self._n, ext))

    def doc(self, x, name):
        if isinstance(x, (str, os.PathLike)):
            return _path(x, name)
        if not isinstance(x, collections.abc.Mapping):
            raise _type_error(name, "a path or a dict in the file's form", x)
        path = self._name("json")  # JSON is YAML: the readers take it
        try:
            text = json.dumps(x, indent=1, default=_json_number)
        except (TypeError, ValueError) as e:
            raise TypeError("%s: %s" % (name, e)) from None
        with open(path, "w") as f:
            f.write(text)
        self.names[path] = ("%s (a dict)" % name, False, None)
        return path

    def data(self, x, name="data"):
        if isinstance(x, (str, os.PathLike)):
            return _path(x, name)
        if not _is_data(x):
            raise _type_error(name, _DATA, x)
        # A DataFrame or a dict of arrays with the canonical columns, written
        # with each number exact (shortest round trip) for the program's reader.
        path = self._name("csv")
        items = list(x.items())
        self.names[path] = (name, True, getattr(x, "index", None))
        _gyrocal.write_columns_csv(path, [str(c) for c, _ in items], [_column(v, name, c) for c, v in items])
        return path

    def out(self, ext):
        return self._name(ext)

    def close(self):
        self._dir.cleanup()

    def renamed(self, e):
        """e with the temporaries it names replaced by the user's names: a
        data file's line as the row of the user's frame (its header is line
        1), a column the reader names as that column."""
        if not any(p in str(e) for p in self.names):
            return None
        problem, row, column = e.problem, None, None
        name, is_data, index = self.names.get(e.file, (None, False, None))
        if name is None:
            message = str(e)
        elif is_data:
            where = name
            if e.line >= 2:
                row = e.line - 2
                where += ": row %d" % row
                if index is not None and not _default_index(index, row):
                    where += " (index %r)" % (index[row],)
            m = re.match(r"column '([^']*)': (.*)", problem, re.S) if row is not None else None
            if m:
                column, problem = m.groups()
                where += ", column " + column
            message = where + ": " + problem
        else:
            message = name + ": " + problem
        for path, (user, _, _) in self.names.items():
            message = message.replace(path, user)
            problem = problem.replace(path, user)
        return _error(message, problem, row, column)


def _default_index(index, row):
    try:
        return row < len(index) and index[row] == row
    except Exception:
        return True


def _column(values, name, key):
    """A column as numbers (a float64 array, read in place when it is one)
    or, for text such as the station, a list of str."""
    import numpy as np
    a = values.to_numpy() if hasattr(values, "to_numpy") else np.asarray(values)
    if a.ndim != 1:
        raise TypeError("%s: column %r is not a 1-D sequence (%d-D)" % (name, str(key), a.ndim))
    if a.dtype.kind in "biuf":
        return a
    return [str(v) for v in a]


def _with_files(work):
    files = _Files()
    try:
        return work(files)
    except Error as e:
        renamed = files.renamed(e)
        if renamed is None:
            raise
        raise renamed from None
    finally:
        files.close()


def _runs(data):
    if isinstance(data, (list, tuple)):
        for i, d in enumerate(data):
            if not _is_data(d):
                raise _type_error("data[%d]" % i, _DATA, d)
        return list(data)
    if not _is_data(data):
        raise _type_error("data", _DATA + ", or a list of them", data)
    return [data]


def _exclusions(exclude):
    if isinstance(exclude, str):
        return [exclude]  # one exclusion, not its characters
    if not isinstance(exclude, collections.abc.Iterable):
        raise _type_error("exclude", '"ID" or "ID:T0-T1" strings', exclude)
    return [_text(x, "exclude") for x in exclude]


def fit(plan, data, nominal=None, clip_outliers=None, exclude=(), all_terms=False, progress=None):
    """Fits the IEEE 952 model to a campaign, as `gyrocal fit` does.

    plan, nominal: a path or a dict in the file's form. data: a path, a
    pandas DataFrame or a dict of numpy arrays with the canonical columns
    (time_s, station, rate_deg_h or another output column, temp_C), or a list
    of them for several runs; a path named as a station's own log (the
    plan's `data:` file name) feeds that station, as --data does. The
    nominal's T_ref_C must be the plan's. clip_outliers: K
    (--clip-outliers). exclude: "ID" or "ID:T0-T1" strings (--exclude), or
    one such string. Returns the spec as a dict. A triad's plan (sensor:
    triad) takes data with rate_x_..., rate_y_..., rate_z_... columns and
    returns the triad's spec (axes, inter-axis angles); its nominal may be a
    triad's spec or one gyro's for all three, and its fit keys may name one
    gyro's term (x.KEY, all.KEY). An IMU's plan without a table (sensor: imu,
    docs/imu.md) takes one session with time_s, acc_x_<u>.. and rate_x_<u>..
    columns and returns the triad's spec with its `accelerometer` and
    `imu_session` sections. progress: as for allan (stages "reading <file>"
    and "fit"). Errors in a DataFrame name its row and column ("data: row
    17, column rate_deg_h: 'nan' is not finite"; data[1] for a list's
    second)."""
    runs = _runs(data)
    args = (_real(clip_outliers, "clip_outliers", True), _exclusions(exclude), _flag(all_terms, "all_terms"),
            _progress(progress))

    def work(files):
        plan_path = files.doc(plan, "plan")
        nominal_path = files.doc(nominal, "nominal") if nominal is not None else ""
        paths = [files.data(d, "data" if len(runs) == 1 and not isinstance(data, (list, tuple)) else "data[%d]" % i)
                 for i, d in enumerate(runs)]
        out = _gyrocal.fit(plan_path, paths, nominal_path, *args)
        if not out["converged"]:
            raise _error(out["failed"])
        return out["spec"]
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
    progress = _progress(progress)
    return _with_files(lambda files: _gyrocal.plan_check(files.doc(plan, "plan"), files.doc(spec, "spec"), progress))


def plan_design(spec, limits, budget_h, equipment=None, base=None, sample_rate_hz=100.0, max_h=100.0, bin_s=60.0):
    """The shortest plan that decides the limits, as `gyrocal plan design`
    makes it (docs/plan-design.md). spec: the nominal (a path or a dict),
    limits: the limits file (a path or a dict), budget_h: the time the test
    may take (moves and settling included), equipment: the lab's table,
    chamber and site (a path or a dict), base: a plan whose stations are kept
    (only their durations chosen). Returns {"plan": the plan as a dict,
    "plan_yaml": its commented YAML text as --out writes it, "report": the
    report as --format json gives it ({total_h, limits: [{name, nominal,
    limit, sigma, decided, needs_h, ...}], stations: [...], ...}),
    "markdown": the report as Markdown}."""
    import yaml

    budget_h = _real(budget_h, "budget_h")
    if not 0 < budget_h <= 1e4:
        raise _error("budget_h: %r h is not in (0, 10000]" % budget_h)
    max_h = _real(max_h, "max_h")
    if not 0 < max_h <= 1e4:
        raise _error("max_h: %r h is not in (0, 10000]" % max_h)
    sample_rate_hz = _real(sample_rate_hz, "sample_rate_hz")
    if not 0 < sample_rate_hz <= 1e5:
        raise _error("sample_rate_hz: %r Hz is not in (0, 1e5]" % sample_rate_hz)
    bin_s = _real(bin_s, "bin_s")
    if not bin_s > 0:
        raise _error("bin_s: %r s is not positive" % bin_s)

    def work(files):
        out = _gyrocal.plan_design(files.doc(spec, "spec"), files.doc(limits, "limits"), budget_h,
                                   "" if equipment is None else files.doc(equipment, "equipment"),
                                   "" if base is None else files.doc(base, "base"), sample_rate_hz, max_h, bin_s)
        out["plan"] = yaml.safe_load(out["plan_yaml"])
        return out

    return _with_files(work)


def simulate(spec, plan, seed=0, output="rate_deg_h", progress=None, station=None):
    """A run of the gyro of `spec` over `plan`: a dict of numpy arrays
    time_s, station (a list), the output column, temp_C, and temp_chamber_C
    when the plan's temperature.log_chamber is set. A triad's plan gives
    each gyro's column (rate_x_deg_h, ...). seed: an integer from 0 to
    2**64 - 1. station: this station alone, as its own log (the plan's
    data:) holds it; None: the plan's other stations, as `gyrocal simulate`
    writes them without --station. progress: as for allan (stage
    "simulate")."""
    seed = _integer(seed, "seed")
    if not 0 <= seed < 2 ** 64:
        raise _error("seed: %d is not from 0 to 2**64 - 1" % seed)
    output, progress = _text(output, "output"), _progress(progress)
    station = "" if station is None else _text(station, "station")
    run = _with_files(lambda files: _gyrocal.simulate(files.doc(spec, "spec"), files.doc(plan, "plan"), seed, output,
                                                      progress, station))
    # What `gyrocal simulate` prints as notes (a station beyond the spec's
    # full scale, pulse output's quantization), as Python warnings: the dict
    # stays one of arrays, fit's data as it is.
    for note in run.pop("notes"):
        warnings.warn("gyrocal: note: " + note, stacklevel=2)
    return run


def compensate(spec, data, plan=None, progress=None):
    """The data compensated with the spec, as `gyrocal compensate` writes it:
    a dict of the output file's columns (numpy arrays; station as a list).
    plan: the stations' specific force, which a spec with g-terms needs. A
    triad's spec gives the rates in unit axes (rate_x_..., rate_y_..., rate_z_...);
    an IMU's spec (docs/imu.md) gives acc_x_m_s2.. and rate_x_deg_s.. in the
    accelerometers' frame. progress: as for allan (stage "compensate")."""
    if not _is_data(data):
        raise _type_error("data", _DATA, data)
    progress = _progress(progress)

    def work(files):
        out = files.out("csv")
        _gyrocal.compensate(files.doc(spec, "spec"), files.data(data), out,
                            files.doc(plan, "plan") if plan is not None else "", progress)
        return _finite_columns(_read_columns(out))
    return _with_files(work)


def _finite_columns(columns):
    """The compensated columns, refused where one holds NaN or inf."""
    import numpy as np
    for name, values in columns.items():
        if isinstance(values, np.ndarray):
            bad = np.flatnonzero(~np.isfinite(values))
            if bad.size:
                raise _error("compensate: row %d, column %s: %r: the spec gives no finite value there"
                             % (bad[0], name, float(values[bad[0]])), row=int(bad[0]), column=name)
    return columns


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
    return _with_files(lambda files: _gyrocal.accept(files.doc(spec, "spec"), files.doc(limits, "limits")))


def read_spec(path):
    """The spec file at path as a dict (its JSON form)."""
    return _gyrocal.read_spec(_path(path, "path"))


def write_spec(spec, path, format=None):
    """Writes a spec dict to path (YAML, or JSON for a .json path or
    format="json"), atomically, after reading it back as gyrocal does: a dict
    gyrocal would not read raises Error and writes nothing; so does a path
    that is the spec's own file."""
    path = _path(path, "path")
    fmt = _text(format, "format") if format is not None else ("json" if path.endswith(".json") else "yaml")
    return _with_files(lambda files: _gyrocal.write_spec_file(files.doc(spec, "spec"), path, fmt))
