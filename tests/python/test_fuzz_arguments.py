"""Every call of the module under random hostile arguments, as a notebook
user's slips and a script's unset variables make them: None, NaN, inf,
1e300, empty and NUL strings, folders and devices for paths, dicts that are
no file, arrays of the wrong shape, type or memory layout. Each call either
returns or raises TypeError or ValueError (gyrocal.Error is one); nothing
crashes the interpreter, and no returned number is NaN or inf. The calls run
in a child interpreter (a crash there is a failed test naming the call)."""
import os
import subprocess
import sys

import pytest

SOURCE = os.environ["GYROCAL_SOURCE_DIR"]

CHILD = r'''
import math, os, random, sys, tempfile
import numpy as np
import gyrocal

S = os.environ["GYROCAL_SOURCE_DIR"]
SPEC = S + "/data/specs/table1_fog.yaml"
PLAN = S + "/testplans/acceptance_campaign.yaml"
TRIAD = S + "/testplans/mems_imu_acceptance.yaml"
DATA = S + "/data/campaign/table1_campaign.csv"
LIMITS = S + "/testplans/limits_table1.yaml"
tmp = tempfile.mkdtemp()
garbage = os.path.join(tmp, "garbage.bin")
with open(garbage, "wb") as f:
    f.write(bytes(range(256)) * 8)
folder = os.path.join(tmp, "folder")
os.mkdir(folder)

nan, inf = float("nan"), float("inf")
PATHS = [SPEC, PLAN, TRIAD, DATA, LIMITS, "", "\0", SPEC + "\0x", "/", folder, "/dev/null", garbage,
         os.path.join(tmp, "missing.yaml"), None, 0, 1.5, b"bytes", [SPEC], {}, {"gyrocal_spec": 1},
         {"gyrocal_plan": 1, "stations": []}, {"gyrocal_spec": 1, "parameters": {"bias_deg_h": {"value": nan}}},
         {"gyrocal_limits": 1, "limits": {"bias_deg_h": {"max_abs": -1}}}, {"time_s": [0.0, 1.0]},
         {"time_s": np.array([0.0, 1.0]), "rate_deg_h": np.array([nan, 1.0])}]
NUMBERS = [0, -1, 1, 1e300, -1e300, nan, inf, -inf, 1e-300, True, "1", None, 2 ** 63, np.float32(2.5),
           np.array([1.0]), 100.0]
STRINGS = ["", "\0", "octave", "decade", "all", "bogus", "a" * 10000, "deg_s", "rad_s", None, 3]
rng_arrays = np.random.default_rng(5)
ARRAYS = [np.array([]), np.zeros(3), np.full(1000, nan), np.zeros(5000), rng_arrays.standard_normal(20000),
          rng_arrays.standard_normal(20000).astype(np.float32), np.arange(5000), np.zeros((100, 3)),
          rng_arrays.standard_normal(40000)[::2], np.array(["a", "b"], dtype=object), [1.0, 2.0], None, "x",
          np.array([1.0, inf] * 3000)]
TAUS = ["octave", "decade", "all", [], [0.0], [-1.0], [nan], [1e300], [0.1, 0.1], [1, 2, 3], None, "x"]


def pick(pool):
    return pool[random.randrange(len(pool))]


RATE = rng_arrays.standard_normal(20000)
FOG, FOG_LIMITS = S + "/data/specs/fog_acceptance_nominal.yaml", S + "/testplans/limits_fog_acceptance.yaml"
# Each call's valid arguments, and the hostile values each may take instead.
CALLS = {
    "allan": (gyrocal.allan, dict(rate=RATE, sample_rate_hz=100.0, taus="octave", unit="deg_h", clip_outliers=None,
                                  tau_min_s=None, threads=2),
              dict(rate=ARRAYS, sample_rate_hz=NUMBERS, taus=TAUS, unit=STRINGS, clip_outliers=NUMBERS,
                   tau_min_s=NUMBERS, threads=[1, 0, -1, 10 ** 9, 1.5, None, 2 ** 63])),
    "fit": (gyrocal.fit, dict(plan=PLAN, data=[DATA], nominal=None, clip_outliers=None, exclude=(), all_terms=False),
            dict(plan=PATHS, data=[[], (), [None], [folder], [garbage], [DATA, DATA]] + PATHS, nominal=PATHS,
                 clip_outliers=NUMBERS, exclude=["x", ["x"], [None], None, ["drift"], [1]],
                 all_terms=[None, 1, "yes"])),
    "plan_check": (gyrocal.plan_check, dict(plan=PLAN, spec=SPEC), dict(plan=PATHS, spec=PATHS)),
    "compensate": (gyrocal.compensate, dict(spec=SPEC, data=DATA, plan=None), dict(spec=PATHS, data=PATHS, plan=PATHS)),
    "plan_design": (gyrocal.plan_design, dict(spec=FOG, limits=FOG_LIMITS, budget_h=1.0, equipment=None,
                                              sample_rate_hz=100.0, max_h=0.5),
                    dict(spec=PATHS, limits=PATHS, budget_h=NUMBERS, equipment=PATHS, sample_rate_hz=NUMBERS,
                         max_h=[n for n in NUMBERS if n not in (1e300, 100.0)])),
    "simulate": (gyrocal.simulate, dict(spec=SPEC, plan=S + "/testplans/six_position.yaml", seed=0, output="rate_deg_h"),
                 dict(spec=PATHS, plan=PATHS, seed=[1, -1, 2 ** 70, nan, None, "1"],
                      output=STRINGS + ["rate_deg_s", "pulses", "dtheta_deg"])),
    "accept": (gyrocal.accept, dict(spec=SPEC, limits=LIMITS), dict(spec=PATHS, limits=PATHS)),
    "read_spec": (gyrocal.read_spec, dict(path=SPEC), dict(path=PATHS)),
    "write_spec": (gyrocal.write_spec, dict(spec=gyrocal.read_spec(SPEC), path=os.path.join(tmp, "out.yaml"), format=None),
                   dict(spec=[{}, {"gyrocal_spec": 1}, None, 1, [], {"x": nan}],
                        path=["", "\0", folder, "/dev/full", None, os.path.join(tmp, "spec.yaml.x"), os.path.join(tmp, "no", "out.yaml")],
                        format=["yaml", "json", "xml", 1])),
}


def call(name):
    """The call with one or two of its arguments replaced by hostile ones."""
    function, valid, hostile = CALLS[name]
    args = dict(valid)
    for key in random.sample(sorted(hostile), min(len(hostile), 1 if random.random() < 0.7 else 2)):
        args[key] = pick(hostile[key])
    print("  %s(%s)" % (name, ", ".join("%s=%s" % (k, repr(v)[:60]) for k, v in args.items() if v is not valid.get(k))),
          flush=True)
    return function(**args)


def finite(x, where="result"):
    if isinstance(x, float) and not math.isfinite(x):
        raise AssertionError("%s is %r" % (where, x))
    if isinstance(x, dict):
        for k, v in x.items():
            finite(v, "%s[%r]" % (where, k))
    elif isinstance(x, (list, tuple)):
        for i, v in enumerate(x):
            finite(v, "%s[%d]" % (where, i))


random.seed(int(sys.argv[1]))
for i in range(int(sys.argv[2])):
    name = pick(sys.argv[3].split(","))
    state = random.getstate()
    print("call %d: %s (random state hash %d)" % (i, name, hash(state) % 10 ** 8), flush=True)
    try:
        out = call(name)
    except (TypeError, ValueError):
        continue
    finite(out if not hasattr(out, "__dict__") else vars(out))
print("all calls returned or raised TypeError/ValueError", flush=True)
'''


@pytest.mark.parametrize("seed,calls,names", [
    (1, 120, "allan"),
    (2, 60, "read_spec,write_spec,accept"),
    (3, 40, "fit,plan_check,compensate"),
    (4, 30, "simulate,plan_design"),
])
def test_hostile_arguments_never_crash(seed, calls, names):
    r = subprocess.run([sys.executable, "-c", CHILD, str(seed), str(calls), names], capture_output=True, text=True,
                       env=os.environ, timeout=280, cwd=os.path.dirname(os.path.abspath(__file__)))
    last = [line for line in r.stdout.splitlines() if line.startswith("call ")][-1:] or ["(before any call)"]
    assert r.returncode == 0, "%s; exit %d after %s\n%s" % (names, r.returncode, last[0], r.stderr[-3000:])
    assert "all calls returned" in r.stdout
