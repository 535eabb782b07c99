#!/usr/bin/env python3
"""Writes the hostile-input cases of this folder (README.md says the format).

Each case is the smallest input that shows one way the world breaks a run:
an output naming an input, a device, a plan key past what its meaning
allows, a key twice, a name carrying code, a BOM, milliseconds under time_s,
a clipped or swapped column. Run from anywhere: python3 tests/hostile/make_cases.py
"""
import math
import os
import random
import re
import shutil

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(os.path.dirname(HERE))


def shipped(rel):
    with open(os.path.join(SRC, rel), encoding="utf-8") as f:
        return f.read()


def edited(rel, pattern, replacement, literal=False):
    """The shipped file with one match of pattern replaced (literally: no \\1 or \\n expanded)."""
    text = shipped(rel)
    new, n = re.subn(pattern, (lambda m: replacement) if literal else replacement, text, count=1, flags=re.M)
    assert n == 1, (rel, pattern)
    return new


def static_csv(n=4000, rate_hz=100.0, seed=7, time_scale=1.0, bom=False, start=0, jitter=0):
    """A still gyro's rate series; time_s = start + its time in s times time_scale, each plus or minus
    `jitter` (whole counts, as a logger's clock)."""
    rng = random.Random(seed)
    rows = ["time_s,rate_deg_h"]
    for k in range(n):
        t = start + k / rate_hz * time_scale + (rng.choice((-jitter, 0, jitter)) if jitter else 0)
        time_format = "%.0f" if start or jitter else "%.6g"  # whole counts stay whole
        rows.append((time_format + ",%.6f") % (t, 5.0 + rng.gauss(0.0, 30.0)))
    text = "\n".join(rows) + "\n"
    return ("\ufeff" + text) if bom else text


def campaign_head(lines=3000):
    return "".join(shipped("data/campaign/table1_campaign.csv").splitlines(True)[:lines])


CASES = []


def case(name, why, args, exit_code=2, files=None, stderr=(), stdout=(), stderr_lacks=(), stdout_lacks=(),
         stderr_max_chars=None):
    CASES.append(dict(name=name, why=why, args=args, exit=exit_code, files=files or {}, stderr=stderr,
                      stdout=stdout, stderr_lacks=stderr_lacks, stdout_lacks=stdout_lacks,
                      stderr_max_chars=stderr_max_chars))


PLAN = "$SRC/testplans/acceptance_campaign.yaml"
SPEC = "$SRC/data/specs/table1_fog.yaml"
TRIAD_PLAN = "$SRC/testplans/mems_imu_acceptance.yaml"
IMU_PLAN = "$SRC/testplans/imu_free_rotation.yaml"
HAND = "$SRC/data/imu/hand_session.csv"
SMALL = {"d.csv": "time_s,station,rate_deg_h,temp_C\n0,sf+1,3600,25\n0.05,sf+1,3601,25\n"}

# --- outputs over inputs, devices, partial results -------------------------
case("out-is-data-fit", "fit --out naming its own --data destroyed the only copy of the log",
     "fit --plan %s --data d.csv --out ./d.csv" % PLAN, files=SMALL,
     stderr=["--out names the same file as the input --data"])
case("out-is-data-compensate", "compensate over its own input",
     "compensate --spec %s --data d.csv --out d.csv" % SPEC, files=SMALL,
     stderr=["--out names the same file as the input --data"])
case("report-is-spec-accept", "accept --report naming the spec",
     "accept --spec s.yaml --limits $SRC/testplans/limits_table1.yaml --report s.yaml",
     files={"s.yaml": shipped("data/specs/table1_fog.yaml")},
     stderr=["--report names the same file as the input --spec"])
case("out-is-spec-export", "export over its spec",
     "export --spec s.yaml --to matlab --out s.yaml", files={"s.yaml": shipped("data/specs/table1_fog.yaml")},
     stderr=["--out names the same file as the input --spec"])
case("out-is-plan-simulate", "simulate over its plan",
     "simulate --spec %s --plan p.yaml --out p.yaml --seed 1" % SPEC,
     files={"p.yaml": shipped("testplans/six_position.yaml")},
     stderr=["--out names the same file as the input --plan"])
case("out-dev-full", "a full device must fail the run, not be replaced by a regular file",
     "export --spec %s --to json --out /dev/full" % SPEC, stderr=["No space left on device"], stderr_lacks=["wrote"])
case("export-kalibr-accel-random-walk-1e300",
     "an accelerometer random walk of 1e300 was written to Kalibr's file as is",
     "export --spec %s --to kalibr --update-rate-hz 100 --accel-noise-density 2e-3 --accel-random-walk 1e300"
     " --out k.yaml" % SPEC, stderr=["--accel-random-walk 1e+300: above 1 m/s^3/sqrt(Hz), not an accelerometer's"])
case("out-dev-null", "a device is written through", "export --spec %s --to json --out /dev/null" % SPEC, exit_code=0)
case("import-plot-missing-folder", "one output that cannot be written keeps the others as they were",
     "import --plan %s --in $SRC/data/campaign/table1_campaign.csv --out c.csv --report r.md --plot nofolder/p.svg" % PLAN,
     stderr=["nofolder/p.svg"])
case("allan-plot-missing-folder", "allan's table and spec are kept when its plot cannot be written",
     "allan --data d.csv --out a.csv --spec-out n.yaml --plot nofolder/a.svg",
     files={"d.csv": static_csv(), "n.yaml": shipped("data/specs/table1_fog.yaml")}, stderr=["nofolder/a.svg"])

case("out-dev-stdout", "--out /dev/stdout replaced the /dev/stdout link with a regular file",
     "export --spec %s --to json --out /dev/stdout" % SPEC, exit_code=0, stdout=['"eps_K_ppm"'])
case("allan-spec-out-dev-null", "--spec-out /dev/null was read as a spec to merge into",
     "allan --data d.csv --out a.csv --spec-out /dev/null", files={"d.csv": static_csv()}, exit_code=0)
case("allan-spec-out-dev-full", "--spec-out /dev/full was read, without end, as a spec to merge into",
     "allan --data d.csv --out a.csv --spec-out /dev/full", files={"d.csv": static_csv()},
     stderr=["No space left on device"])
case("empty-report-name", "an empty --report (an unset variable) was taken as no report",
     "accept --spec %s --limits $SRC/testplans/limits_table1.yaml --report ''" % SPEC, stderr=["--report: an empty file name"])
case("empty-nominal-name", "an empty --nominal fitted without a nominal",
     "fit --plan %s --data d.csv --out s.yaml --nominal ''" % PLAN, files=SMALL, stderr=["--nominal: an empty file name"])
case("fix-1e300", "--fix bias_deg_h=1e300 ended in a raw solver report and exit 1",
     "fit --plan %s --data $SRC/data/campaign/table1_campaign.csv --out s.yaml --fix bias_deg_h=1e300" % PLAN,
     stderr=["bias_deg_h must lie in"], stderr_lacks=["Ceres"])
case("export-kalibr-option-to-json", "an accelerometer noise given to a JSON export was dropped without a word",
     "export --spec %s --to json --accelerometer-noise 0.001,0.0001 --out e.json" % SPEC,
     stderr=["--accelerometer-noise: an option of --to kalibr only"])
case("compensate-window-inf", "an infinite dT/dt window was taken (no window at all)",
     "compensate --spec %s --data d.csv --out c.csv --dTdt-window-s inf" % SPEC, files=SMALL,
     stderr=["the dT/dt window must be a positive number of seconds"])
case("triad-import-table-rate-mapped", "a triad's import dropped a mapped table-rate column without a word",
     "import --plan $SRC/testplans/triad_rate_table.yaml --in tri.csv --out o.csv "
     "--columns time_s=t,rate_x_deg_s=gx,rate_y_deg_s=gy,rate_z_deg_s=gz,table_rate_deg_s=tr",
     files={"tri.csv": "t,gx,gy,gz,tr\n0,1,2,3,10\n0.01,1,2,3,10\n"},
     stderr=["tri.csv:1: --columns maps table_rate_deg_s, which a triad's import does not read"])
case("spec-eps-K-minus-1e6", "eps_K of -1e6 ppm divides by zero: inf in every simulated row",
     "simulate --spec s.yaml --plan $SRC/testplans/six_position.yaml --out d.csv --seed 1",
     files={"s.yaml": edited("data/specs/table1_fog.yaml", r"^  eps_K_ppm: .*$", "  eps_K_ppm: -1e6")},
     stderr=["eps_K_ppm"])
case("spec-full-scale-tiny", "a full scale of 1e-300 deg/s simulated rows of -nan",
     "simulate --spec s.yaml --plan $SRC/testplans/six_position.yaml --out d.csv --seed 1",
     files={"s.yaml": edited("data/specs/table1_fog.yaml", r"^T_ref_C: (.*)$", "T_ref_C: \\1\nfull_scale_deg_s: 1e-300")},
     stderr=["full_scale_deg_s"])

case("spec-misspelt-noise", "a misspelt 'noise' section was carried unread: a noise-free simulation, exit 0",
     "simulate --spec s.yaml --plan $SRC/testplans/six_position.yaml --out d.csv --seed 1",
     files={"s.yaml": edited("data/specs/table1_fog.yaml", r"^noise:", "nosie:")}, stderr=["did you mean 'noise'"])
case("spec-misspelt-parameters", "a misspelt 'parameters' section made every parameter 0, exit 0",
     "export --spec s.yaml --to json --out e.json",
     files={"s.yaml": edited("data/specs/table1_fog.yaml", r"^parameters:", "paramters:")},
     stderr=["did you mean 'parameters'"])

# --- the IMU and its plans -------------------------------------------------
case("imu-two-logs", "an IMU session is one log: the second was silently ignored",
     "fit --plan %s --data %s --data %s --out s.yaml" % (IMU_PLAN, HAND, HAND), stderr=["an IMU session is one log"])
case("import-imu-plan", "import given an IMU plan said only \"unknown key 'procedure'\"",
     "import --plan %s --in %s --out c.csv" % (IMU_PLAN, HAND), stderr=["is not cut into stations by import"])
case("imu-initial-static-longer-than-log", "initial_static_s past the log's still start crashed (SIGSEGV)",
     "fit --plan p.yaml --data %s --out s.yaml" % HAND,
     files={"p.yaml": edited("testplans/imu_free_rotation.yaml", r"^initial_static_s: 30", "initial_static_s: 60")},
     stderr=["initial_static_s"], stderr_lacks=["Segmentation", "nan"])
case("imu-initial-static-1e9", "initial_static_s of 1e9 crashed",
     "fit --plan p.yaml --data %s --out s.yaml" % HAND,
     files={"p.yaml": edited("testplans/imu_free_rotation.yaml", r"^initial_static_s: 30", "initial_static_s: 1e9")},
     stderr=["initial_static_s"])
case("ferraris-mount-axis-twice", "a hold naming one axis twice was accepted",
     "fit --plan p.yaml --data $SRC/data/imu/ferraris_session.csv --out s.yaml",
     files={"p.yaml": edited("testplans/imu_ferraris.yaml", r"mount: \{Z: up\}", "mount: {Z: up, X: up}")},
     stderr=["twice"])

# --- strict readers ---------------------------------------------------------
case("plan-duplicate-key", "a key twice: the first won in a plan, silently",
     "plan check --plan p.yaml --spec %s" % SPEC,
     files={"p.yaml": edited("testplans/six_position.yaml", r"^sample_rate_hz: (.*)$", "sample_rate_hz: \\1\nsample_rate_hz: 10")},
     stderr=["sample_rate_hz", "twice"])
case("spec-duplicate-key", "a key twice: the last won in a spec, silently",
     "export --spec s.yaml --to json --out e.json",
     files={"s.yaml": edited("data/specs/table1_fog.yaml", r"^T_ref_C: (.*)$", "T_ref_C: \\1\nT_ref_C: 40")},
     stderr=["T_ref_C", "twice"])
case("spec-sensor-quad", "an unknown sensor was read as a single gyro (Kalibr noise density 0)",
     "export --spec s.yaml --to kalibr --out k.yaml",
     files={"s.yaml": "sensor: quad\n" + shipped("data/specs/table1_fog.yaml")}, stderr=["quad"])
case("simulate-table-rate-1e300", "a table rate of 1e300 simulated rows of -nan",
     "simulate --spec %s --plan p.yaml --out d.csv --seed 1" % SPEC,
     files={"p.yaml": edited("testplans/rate_table_scale_factor.yaml", r"table_rate_deg_s: [-0-9.e+]+", "table_rate_deg_s: 1e300")},
     stderr=["table_rate_deg_s"])
case("spec-T-ref-1e300", "T_ref_C of 1e300 simulated rows of -nan",
     "simulate --spec s.yaml --plan $SRC/testplans/six_position.yaml --out d.csv --seed 1",
     files={"s.yaml": edited("data/specs/table1_fog.yaml", r"^T_ref_C: .*$", "T_ref_C: 1e300")}, stderr=["T_ref_C"])
case("plan-duration-1e12", "plan check ran on with a growing memory: a plan out of proportion is refused at once",
     "plan check --plan p.yaml --spec %s" % SPEC,
     files={"p.yaml": edited("testplans/static_drift.yaml", r"duration_s: 36000", "duration_s: 1e12")},
     stderr=["samples"])
case("limits-max-zero", "a noise limit of max 0 can never pass",
     "accept --spec %s --limits l.yaml" % SPEC,
     files={"l.yaml": edited("testplans/limits_table1.yaml", r"N_deg_rt_h:\s*\{max: 0.6\}", "N_deg_rt_h: {max: 0}")},
     stderr=["N_deg_rt_h"])
case("csv-bom", "a UTF-8 BOM gave \"no 'time_s' column\"", "allan --data d.csv --out a.csv",
     files={"d.csv": static_csv(bom=True)}, exit_code=0)
case("csv-time-in-ms", "milliseconds under a time_s header", "allan --data d.csv --out a.csv",
     files={"d.csv": static_csv(time_scale=1000.0)}, stderr=["millisecond"])
case("csv-time-in-ms-read-so", "milliseconds under time_s, read so by the user's word",
     "allan --data d.csv --out a.csv --time-unit ms", files={"d.csv": static_csv(time_scale=1000.0)}, exit_code=0,
     stdout=["N"])
case("csv-time-in-ns", "a 20 Hz gyro's nanoseconds under time_s were read as a sample every 1.6 years, exit 0",
     "allan --data d.csv --out a.csv", files={"d.csv": static_csv(rate_hz=20.0, time_scale=1e9)},
     stderr=["time_s rises by 5e+07 per sample, in whole numbers: nanoseconds (a 20 Hz gyro) under a time_s header?"])
case("csv-time-in-ns-read-so", "nanoseconds under time_s, read so by the user's word",
     "allan --data d.csv --out a.csv --time-unit ns", files={"d.csv": static_csv(rate_hz=20.0, time_scale=1e9)},
     exit_code=0, stdout=["N"])
case("csv-time-unix-ms-1khz", "Unix time in ms at 1 kHz (a step of 1) was read as a 1 Hz record, exit 0",
     "allan --data d.csv --out a.csv", files={"d.csv": static_csv(rate_hz=1000.0, time_scale=1e3, start=1766620800000)},
     stderr=["time_s starts at 1.76662e+12, past any clock in seconds: milliseconds (a 1000 Hz gyro)"])
case("csv-time-in-ms-jitter", "20 Hz ms stamps with a count of jitter were read as a sample every 50 s, exit 0",
     "allan --data d.csv --out a.csv", files={"d.csv": static_csv(rate_hz=20.0, time_scale=1e3, jitter=1)},
     stderr=["milliseconds (a 20 Hz gyro)"])
case("csv-ten-second-samples", "a drift log of whole 10 s samples is seconds when the user says so",
     "allan --data d.csv --out a.csv --time-unit s", files={"d.csv": static_csv(rate_hz=0.1)}, exit_code=0)
case("csv-huge-field", "a 300 kB field was echoed whole on stderr", "allan --data d.csv --out a.csv",
     files={"d.csv": "time_s,rate_deg_h\n0,1\n0.01," + "9" * 300000 + "x\n"}, stderr_max_chars=1500)

# --- names that carry code ---------------------------------------------------
HOSTILE_MODEL = r"FOG\nsystem('touch injected'); % \"quoted\" # : ; \\ end"
case("matlab-injection", "a model name carrying MATLAB code was written as an executable line",
     "export --spec s.yaml --to matlab --out /dev/stdout",
     files={"s.yaml": edited("data/specs/table1_fog.yaml", r"^gyro: \{model: ([^,}]*)", 'gyro: {model: "' + HOSTILE_MODEL + '"', literal=True)},
     exit_code=0, stdout_lacks=["\nsystem('touch injected')"])
case("kalibr-injection", "a model name carrying YAML keys injected them into imu.yaml",
     "export --spec s.yaml --to kalibr --update-rate-hz 100 --accelerometer-noise 2e-3,3e-4 --out /dev/stdout",
     files={"s.yaml": edited("data/specs/table1_fog.yaml", r"^gyro: \{model: ([^,}]*)",
                             r'gyro: {model: "FOG\nupdate_rate: 1\nrostopic: /evil"', literal=True)},
     exit_code=0, stdout_lacks=["\nupdate_rate: 1\n", "\nrostopic: /evil"])

case("fit-test-date-not-a-day", "a test date that is no day (30 February) went into the spec, and the fleet's drift rates rest on it",
     "fit --plan %s --data d.csv --out s.yaml --test-date 2026-02-30" % PLAN, files=SMALL,
     stderr=["--test-date: '2026-02-30' is not a date as ISO 8601 writes it"])
case("fit-test-date-us-order", "12/14/2026 was carried as the test date",
     "fit --plan %s --data d.csv --out s.yaml --test-date 12/14/2026" % PLAN, files=SMALL,
     stderr=["is not a date as ISO 8601 writes it"])
case("fit-test-date-9999", "a test date of 9999-12-31 went into the spec: last in every history, every drift rate near 0",
     "fit --plan %s --data d.csv --out s.yaml --test-date 9999-12-31" % PLAN, files=SMALL,
     stderr=["--test-date: '9999-12-31' is after today"])
case("fit-serial-line-break", "a serial with a line break split the fleet's tables and the sheet's header",
     "fit --plan %s --data d.csv --out s.yaml --serial \"$(printf 'SN1\\nrow2')\"" % PLAN, files=SMALL,
     stderr=["--serial 'SN1", "': holds a control character"])
case("fit-max-samples-nan", "--max-samples nan compared false with every plan's size: the limit was lifted",
     "fit --plan %s --data d.csv --out s.yaml --max-samples nan" % PLAN, files=SMALL,
     stderr=["--max-samples: nan is not a number of samples"])

case("limits-coverage-k-zero", "decision.coverage_k 0 judged every value alone: each limit 'decided'",
     "accept --spec %s --limits l.yaml" % SPEC,
     files={"l.yaml": "gyrocal_limits: 1\nlimits:\n  bias_deg_h: {max_abs: 10}\ndecision: {coverage_k: 0}\n"},
     stderr=["coverage_k"])

case("fix-given-twice", "--fix A=0 --fix A=1 silently took the last value",
     "fit --plan %s --data d.csv --out s.yaml --fix theta_x_mrad=0 --fix theta_x_mrad=1" % PLAN, files=SMALL,
     stderr=["'theta_x_mrad' is given twice"])
case("fix-and-free", "--fix A --free A",
     "fit --plan %s --data d.csv --out s.yaml --fix eps_K_asym_ppm --free eps_K_asym_ppm" % PLAN, files=SMALL,
     stderr=["'eps_K_asym_ppm' is given twice (--fix and --free)"])
case("spec-is-a-folder", "a folder given as the spec said 'file is empty'",
     "report --spec $SRC/data --out r.html", stderr=["is a folder, not a file"])
case("plan-design-no-noise-limit", "limits without a noise term crashed plan design (SIGSEGV)",
     "plan design --spec $SRC/data/specs/fog_acceptance_nominal.yaml --limits l.yaml --budget-h 1 --out p.yaml "
     "--equipment $SRC/data/equipment/rate_table.yaml", exit_code=0,
     files={"l.yaml": "gyrocal_limits: 1\nlimits:\n  bias_deg_h: {max_abs: 1.5}\n"},
     stdout=["Every limit decided"], stderr_lacks=["Segmentation"])

case("allan-tau-below-tau0", "a listed tau below the sample interval was silently taken as tau0 (a row twice)",
     "allan --data $SRC/data/campaign/table1_campaign.csv --station drift --taus 0.001,0.01,1 --out a.csv",
     stderr=["0.001 s is shorter than the data's sample interval (tau0 = 0.05 s)"])
case("allan-threads-1e9", "allan --threads 1000000000 started a thread each until the machine killed it (SIGKILL)",
     "allan --data $SRC/data/campaign/table1_campaign.csv --station drift --threads 1000000000 --out a.csv",
     stderr=["--threads: 1000000000 is not a number of threads (1 to 256)"])
case("kalibr-update-rate-1e300", "--update-rate-hz 1e300 was written into Kalibr's imu.yaml",
     "export --spec s.yaml --to kalibr --update-rate-hz 1e300 --out k.yaml",
     files={"s.yaml": shipped("data/specs/table1_fog.yaml")}, stderr=["above 1 MHz"])
case("csv-semicolons", "a ';' log said only \"no 'time_s' column\"",
     "fit --plan $SRC/testplans/six_position.yaml --data d.csv --out s.yaml",
     files={"d.csv": "time_s;station;rate_deg_h;temp_C\n0;p1;10;25\n"},
     stderr=["the header is one column holding ';'", "gyrocal import --delimiter"])

case("plan-design-out-is-equipment", "plan design --out over its --equipment replaced the lab's equipment file",
     "plan design --spec $SRC/data/specs/fog_acceptance_nominal.yaml --limits $SRC/testplans/limits_fog_acceptance.yaml "
     "--budget-h 1 --equipment eq.yaml --out ./eq.yaml",
     files={"eq.yaml": shipped("data/equipment/rate_table.yaml")}, stderr=["--equipment"])
case("plan-design-report-is-base", "plan design --report over its --base replaced the base plan",
     "plan design --spec $SRC/data/specs/fog_acceptance_nominal.yaml --limits $SRC/testplans/limits_fog_acceptance.yaml "
     "--budget-h 1 --base base.yaml --out p.yaml --report base.yaml",
     files={"base.yaml": shipped("testplans/acceptance_campaign.yaml")}, stderr=["--base"])


# --- a triad's own log, read by the single gyro's reader -------------------
# Three turns at 10 deg/s, one about each gyro, with a station column: what
# the single gyro's log reader skips or names, a triad's log gets too.
TRIAD_SMALL_PLAN = """gyrocal_plan: 1
sensor: triad
name: three turns of a triad, one about each gyro
site: {latitude_deg: 45}
sample_rate_hz: 10
T_ref_C: 25
settle_s: 0
stations:
  - {id: x, mount: {X: up, Y: north}, table_rate_deg_s: 10, duration_s: 2}
  - {id: y, mount: {Y: up, Z: north}, table_rate_deg_s: 10, duration_s: 2}
  - {id: z, mount: {Z: up, X: north}, table_rate_deg_s: 10, duration_s: 2}
"""
TRIAD_HEADER = ["time_s", "station", "rate_x_deg_s", "rate_y_deg_s", "rate_z_deg_s", "temp_C"]


def triad_rows(seed=5):
    """60 rows at 10 Hz: 20 of each station, 10 deg/s on its gyro, noise on all three."""
    rng = random.Random(seed)
    rows = []
    for k in range(60):
        on = k // 20
        rates = [rng.gauss(0.0, 0.01) + (10.0 if i == on else 0.0) for i in range(3)]
        rows.append(["%.1f" % (k / 10.0), "xyz"[on]] + ["%.6f" % r for r in rates] + ["25.0"])
    return rows


def triad_log(rows, header=TRIAD_HEADER, sep=",", nl="\n"):
    """The log's text: a line each, header first; a row of one field is written as it is (a comment, a blank)."""
    return "".join(sep.join(r) + nl for r in [header] + rows)


def triad_case(name, why, rows, extra="", header=TRIAD_HEADER, sep=",", nl="\n", **kw):
    case(name, why, "import --plan p.yaml --in log.csv --out c.csv" + extra,
         files={"p.yaml": TRIAD_SMALL_PLAN, "log.csv": triad_log(rows, header, sep, nl)}, **kw)


def triad_edited(k, column, text):
    rows = triad_rows()
    rows[k][TRIAD_HEADER.index(column)] = text
    return rows


TR = triad_rows()
triad_case("triad-crlf-blank-line", "a CRLF log's blank line and an indented comment: 'field 1: '' is not a finite number'",
           TR[:30] + [[""], ["  # the operator paused here"]] + TR[30:], nl="\r\n", exit_code=0, stdout=["60 rows"])
triad_case("triad-bom-quotes-crlf", "a spreadsheet's export: BOM, quoted fields, CRLF",
           [['"%s"' % f for f in r] for r in TR], header=["\ufeff" + '"time_s"'] + ['"%s"' % h for h in TRIAD_HEADER[1:]],
           nl="\r\n", exit_code=0, stdout=["60 rows"])
triad_case("triad-nan-field", "a NaN was named as 'field 4' of its line, not by its column",
           triad_edited(30, "rate_y_deg_s", "nan"), stderr=["log.csv:32: column 'rate_y_deg_s': 'nan' is not a finite number"])
triad_case("triad-huge-field", "a 300 kB field was echoed on stderr up to the message's cut",
           triad_edited(30, "rate_z_deg_s", "9" * 300000 + "x"), stderr=["log.csv:32: column 'rate_z_deg_s':", "(cut; 300001 characters)"],
           stderr_max_chars=1500)
triad_case("triad-short-row", "a row cut short was 'field 5: '' is not a finite number'",
           TR[:10] + [TR[10][:4]] + TR[11:], stderr=["log.csv:12: the row has no field for column 'rate_z_deg_s'"])
triad_case("triad-time-backwards", "time running backwards said only 'time does not increase'",
           TR[:20] + [[TR[21][0]] + TR[20][1:], [TR[20][0]] + TR[21][1:]] + TR[22:],
           stderr=["log.csv:23: time 2.0 is not after the previous row's"])
triad_case("triad-time-1e300", "a last row's time of 1e300 dropped the row and cut the stations again",
           TR[:-1] + [["1e300"] + TR[-1][1:]], stderr=["log.csv:61: time '1e300' (1e+300): beyond any log's clock"])
triad_case("triad-header-repeated", "two logs joined: the second's header mid-file was 'field 1' of its line",
           TR[:30] + [TRIAD_HEADER] + TR[30:], stderr=["log.csv:32: column 'time_s': 'time_s' is not a finite number"])
triad_case("triad-mapped-column-missing", "a mapped column the header lacks was named without the columns found",
           TR, extra=" --columns rate_y_deg_s=gy",
           stderr=["no column 'gy' (mapped to rate_y_deg_s) in the header; found 'time_s', 'station', 'rate_x_deg_s', "
                   "'rate_y_deg_s', 'rate_z_deg_s', 'temp_C' with delimiter ','"])
TR_COMMA = [[f.replace(".", ",") for f in r] for r in TR]
triad_case("triad-decimal-comma", "a decimal comma read without --decimal: 'field 3', not the column",
           TR_COMMA, sep=";", stderr=["log.csv:2: column 'time_s': '0,0' is not a finite number (a decimal comma? give --decimal ,)"])
triad_case("triad-decimal-comma-read-so", "a decimal comma read with --decimal ,", TR_COMMA, sep=";", extra=" --decimal ,",
           exit_code=0, stdout=["60 rows"])
TR_DEAD_X = [r[:2] + ["0"] + r[3:] for r in TR]
case("triad-gyro-dead", "a dead gyro (its column constant) was refused naming neither the log nor the gyro",
     "fit --plan p.yaml --data log.csv --out s.yaml",
     files={"p.yaml": TRIAD_SMALL_PLAN, "log.csv": triad_log(TR_DEAD_X)},
     stderr=["log.csv: gyro x: the output is 0 deg/h in every sample of every station: a dead gyro"])
case("fit-bin-s-below-the-sample-interval", "--bin-s 1e-9 made a bin of every sample: 24 GB, then the OOM killer",
     "fit --plan %s --data d.csv --out s.yaml --bin-s 1e-9" % PLAN, files=SMALL,
     stderr=["--bin-s 1e-09: a bin of fewer than two samples at the plan's"])
case("imu-fit-exclude-ignored", "an IMU fit took --exclude and --fix, and left the spec as it was",
     "fit --plan $SRC/testplans/imu_ferraris.yaml --data $SRC/data/imu/ferraris_session.csv --out s.yaml "
     "--exclude x_rot --fix bias_deg_h=0",
     stderr=["does not use --exclude, --fix"])
case("imu-plan-check-session-1e5-poses", "100 000 poses ran past two minutes",
     "plan check --plan p.yaml --spec $SRC/data/specs/mems_gyro_nominal.yaml",
     files={"p.yaml": edited("testplans/imu_free_rotation.yaml", r"poses: 36", "poses: 100000")},
     stderr=["beyond a hand session's 1e7"])
case("spec-is-dev-zero", "a spec of /dev/zero was read until memory ran out",
     "report --spec /dev/zero --out r.html", stderr=["/dev/zero: larger than 64 MB"])
case("fit-same-log-twice", "one log given twice counted as two runs: every sigma sqrt(2) too small",
     "fit --plan %s --data $SRC/data/campaign/table1_campaign.csv"
     " --data $SRC/data/campaign/../campaign/table1_campaign.csv --out s.yaml" % PLAN,
     stderr=["the same log as", "give each run once"])
case("fit-rate-1e300", "a field of 1e300 ended in the solver's report with exit 1, naming no line",
     "fit --plan %s --data d.csv --out s.yaml" % PLAN,
     files={"d.csv": "time_s,station,rate_deg_h,temp_C\n0,sf+1,3600,25\n0.05,sf+1,1e300,25\n"},
     stderr=["d.csv:3: a rate of 1e+300 deg/h (1e+300 as read): beyond any gyro's range (1e15 deg/h)"])
case("fit-time-1e300", "a last row at 1e300 s was a note only, or re-cut a log's stations",
     "fit --plan %s --data d.csv --out s.yaml" % PLAN,
     files={"d.csv": "time_s,station,rate_deg_h,temp_C\n0,sf+1,3600,25\n1e300,sf+1,3600,25\n"},
     stderr=["d.csv:3: time '1e300' (1e+300): beyond any log's clock"])
case("imu-free-rotation-with-stations", "a free rotation's plan with a stations list: the list was read by nobody",
     "fit --plan p.yaml --data %s --out s.yaml" % HAND,
     files={"p.yaml": edited("testplans/imu_free_rotation.yaml", r"^g_sensitivity: linear",
                             "stations:\n  - {id: a, mount: {Z: up}, duration_s: 10}\ng_sensitivity: linear")},
     stderr=["'stations' is known_rotations'"])
case("imu-free-rotation-of-a-ferraris-log", "a Ferraris log fitted as a free rotation: ia 0 +/- 980 mrad, exit 0",
     "fit --plan %s --data $SRC/data/imu/ferraris_session.csv --out s.yaml" % IMU_PLAN,
     stderr=["ferraris_session.csv:1: the log has a station column"])
def imu_site_case(name, why, site, stderr):
    """The shipped free rotation's session under its plan with another site line."""
    case(name, why, "fit --plan p.yaml --data %s --out s.yaml" % HAND, stderr=stderr,
         files={"p.yaml": edited("testplans/imu_free_rotation.yaml",
                                 r"^site: \{latitude_deg: 48.1, height_m: 520\}", "site: " + site)})


imu_site_case("imu-site-gravity-without-latitude",
              "a site of gravity alone was refused as 'site.latitude_deg' missing, though the guide showed it alone",
              "{gravity_m_s2: 9.80739}", ["'site' lacks latitude_deg: the fit takes out the Earth rate"])
imu_site_case("imu-site-gravity-in-g", "a gravity of 1 (in g) was refused without its value",
              "{latitude_deg: 48.1, gravity_m_s2: 1}", ["'site.gravity_m_s2' is 1: it must lie in (9.7, 9.9) m/s^2"])
case("triad-last-row-cut", "a log cut inside its last field (temp_C '2' of '25.0') was read as a sample",
     "import --plan p.yaml --in log.csv --out c.csv",
     files={"p.yaml": TRIAD_SMALL_PLAN, "log.csv": triad_log(TR)[:-3]},
     stderr=["log.csv:61: the last row has no line end: a file cut short"])


def write_case(c):
    d = os.path.join(HERE, c["name"])
    if os.path.isdir(d):
        shutil.rmtree(d)
    os.makedirs(d)
    for name, text in c["files"].items():
        with open(os.path.join(d, name), "w", encoding="utf-8", newline="") as f:
            f.write(text)
    lines = ["# " + c["why"], "args: " + c["args"], "exit: %d" % c["exit"]]
    esc = lambda f: f.replace("\n", "\\n")  # one line each; the runner reads \n as a newline
    lines += ["stderr: " + esc(f) for f in c["stderr"]] + ["stdout: " + esc(f) for f in c["stdout"]]
    lines += ["stderr_lacks: " + esc(f) for f in c["stderr_lacks"]] + ["stdout_lacks: " + esc(f) for f in c["stdout_lacks"]]
    if c["stderr_max_chars"]:
        lines.append("stderr_max_chars: %d" % c["stderr_max_chars"])
    with open(os.path.join(d, "case"), "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    for c in CASES:
        write_case(c)
    print("%d cases written to %s" % (len(CASES), HERE))
