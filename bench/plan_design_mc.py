#!/usr/bin/env python3
"""Monte-Carlo verification of `gyrocal plan design` (results in
docs/plan-design.md, "Verified by Monte Carlo").

The FOG example of docs/plan-design.md: the plans `plan design` writes at
--budget-h 1.5222 (the shipped campaign's time) and 10.1264 (the time it
needs for every limit), the shipped testplans/acceptance_campaign.yaml, and
its stations with the durations `plan design --base` chooses at the time it
needs for every limit (shipped_long).
For each plan, simulated units are fitted (`fit --nominal`, as plan check's
sigmas assume) and judged (`accept` with the limits):

- nominal: the nominal spec, its theta_x and theta_y drawn for each unit
  from the distribution the held-term share assumes (uniform over the held
  value +/- the plausible range a = u sqrt(3), u as plan check prints it);
  the scatter of each fitted figure about its truth against the predicted
  sigma, and the verdicts against the design's;
- theta0: the same, theta at the held value (the noise-only part of the
  scatter, against plan check's type A sigma);
- KEY inside / KEY outside (designed plans): the nominal with KEY's truth
  1 predicted sigma inside / outside its nearer bound, theta drawn as above;
  the verdict rates of KEY against the normal model (below).

A unit whose truth lies m sigmas inside its nearer bound (m < 0 outside),
judged with coverage k by ISO 14253-1: PASS when x + k sigma is inside, so
P(PASS) = Phi(m - k), P(FAIL) = Phi(-m - k), P(INCONCLUSIVE) the rest
(k = 2, m = 1: 0.159 / 0.0013 / 0.840).

Usage: bench/plan_design_mc.py [--binary GYROCAL] [--runs N] [--decision-runs N]
       [--theta0-runs N] [--long-runs N] [--long-decisions KEYS]
       [--plans short,long,shipped,shipped_long] [--jobs 2] [--work DIR]
       [--sample-rate-hz R] [--summary-only]
The binary defaults to $GYROCAL_BINARY, else build/cli/gyrocal. Each run's
record is appended to WORK/records.jsonl (a run already there is not run
again), and the summary is printed as Markdown on stdout.
"""
import argparse
import concurrent.futures
import json
import math
import os
import random
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading

import yaml

SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NOMINAL = os.path.join(SRC, "data", "specs", "fog_acceptance_nominal.yaml")
LIMITS = os.path.join(SRC, "testplans", "limits_fog_acceptance.yaml")
EQUIPMENT = os.path.join(SRC, "data", "equipment", "rate_table.yaml")
SHIPPED = os.path.join(SRC, "testplans", "acceptance_campaign.yaml")
BUDGETS_H = {"short": 1.5222, "long": 10.1264}  # the shipped campaign's time, and the design's needs_all_h
HELD = ("theta_x_mrad", "theta_y_mrad")
VERDICTS = ("PASS", "FAIL", "INCONCLUSIVE")
PHI = statistics.NormalDist().cdf


def gyrocal(binary, *args, ok=(0,)):
    p = subprocess.run(["nice", "-n", "10", binary, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode not in ok:
        raise RuntimeError(f"gyrocal {' '.join(args)}: exit {p.returncode}: {p.stderr.strip()}")
    return p.stdout


def design(binary, work, budget_h, rate_hz):
    """The designed plan and its report (JSON)."""
    plan = os.path.join(work, f"plan_{budget_h}.yaml")
    out = gyrocal(binary, "plan", "design", "--spec", NOMINAL, "--limits", LIMITS, "--equipment", EQUIPMENT,
                  "--budget-h", str(budget_h), "--sample-rate-hz", str(rate_hz), "--out", plan, "--format", "json")
    return plan, json.loads(out)


def check(binary, plan):
    """plan check's JSON and the held terms' u from its table (`held: KEY U`)."""
    report = json.loads(gyrocal(binary, "plan", "check", "--plan", plan, "--spec", NOMINAL, "--format", "json"))
    table = gyrocal(binary, "plan", "check", "--plan", plan, "--spec", NOMINAL)
    held_u = {k: float(u) for k, u in re.findall(r"held: (\w+) ([0-9.eE+-]+)", table)}
    return report, held_u


def limits_of(path):
    """{key: (nearer bound to the nominal, +1 for an upper bound / -1 lower)} and k."""
    doc = yaml.safe_load(open(path))
    nominal = yaml.safe_load(open(NOMINAL))
    values = {**nominal["parameters"], **nominal["noise"]}
    out = {}
    for key, lim in doc["limits"].items():
        v = values[key]["value"]
        if "max_abs" in lim:
            out[key] = (math.copysign(lim["max_abs"], v), 1 if v >= 0 else -1)
        elif "max" in lim:
            out[key] = (lim["max"], 1)
        elif "min" in lim:
            out[key] = (lim["min"], -1)
    return out, doc.get("decision", {}).get("coverage_k", 2.0)


def truth_spec(overrides, theta_mrad):
    spec = yaml.safe_load(open(NOMINAL))
    for key, value in {**overrides, **theta_mrad}.items():
        block = "parameters" if key in spec["parameters"] else "noise"
        spec[block][key]["value"] = value
    spec["gyro"]["serial"] = "mc"
    return spec


def figure(block, key):
    """(value, sigma) of a fitted spec's entry, (None, bound) when undetermined."""
    e = block.get(key, {})
    if e.get("undetermined"):
        return None, e.get("upper_bound_k2", e.get("upper_bound"))
    return e.get("value"), e.get("sigma")


def run_one(binary, job, keys):
    """Simulate, fit and judge one unit; its record."""
    d = tempfile.mkdtemp(prefix="mc_", dir=job["work"])
    try:
        truth = truth_spec(job["overrides"], job["theta_mrad"])
        yaml.safe_dump(truth, open(os.path.join(d, "truth.yaml"), "w"))
        data, spec = os.path.join(d, "d.csv"), os.path.join(d, "s.yaml")
        gyrocal(binary, "simulate", "--spec", os.path.join(d, "truth.yaml"), "--plan", job["plan"], "--out", data,
                "--seed", str(job["seed"]))
        gyrocal(binary, "fit", "--plan", job["plan"], "--data", data, "--nominal", NOMINAL, "--out", spec)
        os.remove(data)
        out = gyrocal(binary, "accept", "--spec", spec, "--limits", LIMITS, ok=(0, 1, 3))
        fitted = yaml.safe_load(open(spec))
    finally:
        shutil.rmtree(d, ignore_errors=True)
    rec = {k: job[k] for k in ("plan_name", "unit", "seed", "theta_mrad")}
    rec["truth"] = {k: {**truth["parameters"], **truth["noise"]}[k]["value"] for k in keys}
    rec["fit"] = {k: figure(fitted["parameters"] if k in fitted["parameters"] else fitted["noise"], k) for k in keys}
    rec["K_shown"] = not fitted["noise"].get("K_deg_h_rt_h", {}).get("undetermined", True)
    # Optional terms the fit kept (none is in the truth): what a held misalignment can show as.
    rec["kept"] = [k for k, e in fitted["parameters"].items()
                   if k not in keys and k not in HELD and "sigma" in e and not e.get("not_significant")]
    rec["sigma_scale"] = fitted.get("fit", {}).get("sigma_scale")
    rec["warnings"] = len(fitted.get("warnings", []) or [])
    rec["warning_texts"] = [w[:200] for w in fitted.get("warnings", []) or []]
    rec["verdict"] = {}
    for line in out.splitlines():
        m = re.match(r"(\w+)\s.*?\b(PASS|FAIL|INCONCLUSIVE)\b", line)
        if m and m.group(1) in keys:
            rec["verdict"][m.group(1)] = m.group(2)
        if line.startswith("overall:"):
            rec["overall"] = line.split()[1]
    return rec


def units_of(name, report, limits, runs, theta0_runs, decision_runs, decision_keys=None):
    """(unit name, truth overrides, runs) for one plan."""
    units = [("nominal", {}, runs)]
    if name.startswith("shipped"):
        return units
    units.append(("theta0", {}, theta0_runs))
    for lim in report["limits"]:
        key, sigma = lim["name"], lim["sigma"]
        if sigma is None or key not in limits or (decision_keys is not None and key not in decision_keys):
            continue
        bound, side = limits[key]
        units.append((f"{key} inside", {key: bound - side * sigma}, decision_runs))
        units.append((f"{key} outside", {key: bound + side * sigma}, decision_runs))
    return units


def jobs_of(name, plan, units, held_a, work, center_theta):
    """Each unit's runs, theta drawn uniform over center +/- a."""
    jobs = []
    for u, (unit, overrides, runs) in enumerate(units):
        for i in range(runs):
            seed = 1000000 * (1 + ["short", "long", "shipped", "shipped_long"].index(name)) + 10000 * u + i + 1
            rng = random.Random(seed)
            theta = {k: center_theta[k] + (0.0 if unit == "theta0" else rng.uniform(-held_a[k], held_a[k]))
                     for k in HELD}
            jobs.append({"plan_name": name, "plan": plan, "unit": unit, "seed": seed, "overrides": overrides,
                         "theta_mrad": theta, "work": work})
    return jobs


def run_or_refusal(binary, job, keys):
    """A command that refuses the unit (exit 2) is a result too: recorded with its message."""
    try:
        return run_one(binary, job, keys)
    except RuntimeError as e:
        return {**{k: job[k] for k in ("plan_name", "unit", "seed", "theta_mrad")}, "error": str(e)}


def run_all(binary, jobs, keys, records_path, n_jobs):
    done = set()
    if os.path.exists(records_path):
        for line in open(records_path):
            r = json.loads(line)
            done.add((r["plan_name"], r["unit"], r["seed"]))
    todo = [j for j in jobs if (j["plan_name"], j["unit"], j["seed"]) not in done]
    lock, count = threading.Lock(), [0]
    tty = sys.stderr.isatty()
    with open(records_path, "a") as f, concurrent.futures.ThreadPoolExecutor(n_jobs) as pool:
        for rec in pool.map(lambda j: run_or_refusal(binary, j, keys), todo):
            with lock:
                f.write(json.dumps(rec) + "\n")
                f.flush()
                count[0] += 1
                if tty:
                    print(f"\r{count[0]}/{len(todo)} {rec['plan_name']} {rec['unit']}   ", end="", file=sys.stderr)
    if tty and todo:
        print(file=sys.stderr)


def sd_interval(n):
    """95% interval of sd/sigma for n normal draws (chi-square, Wilson-Hilferty)."""
    z, dof = 1.959964, max(n - 1, 3)
    q = [dof * (1 - 2 / (9 * dof) + s * z * math.sqrt(2 / (9 * dof))) ** 3 for s in (-1, 1)]
    return math.sqrt(q[0] / dof), math.sqrt(q[1] / dof)


def fmt(x):
    return "-" if x is None else f"{x:.4g}"


def sigma_rows(name, recs, predicted, type_a):
    """One row per figure with a predicted sigma: scatter of the fitted value about the truth."""
    rows = []
    for key, pred in predicted.items():
        got = [r for r in recs if r["fit"][key][0] is not None]
        if len(got) < 2 or pred is None:
            n_und = len(recs) - len(got)
            rows.append(f"| {name} | {key} | {len(recs)} | undetermined in {n_und} | {fmt(pred)} | - | - | - | - | - "
                        f"| {fmt(type_a.get(key))} |")
            continue
        errs = [r["fit"][key][0] - r["truth"][key] for r in got]
        sd, rms, mean = statistics.stdev(errs), math.sqrt(statistics.fmean(e * e for e in errs)), statistics.fmean(errs)
        within = statistics.fmean(abs(e) <= 2 * r["fit"][key][1] for e, r in zip(errs, got))
        lo, hi = sd_interval(len(errs))
        ok = "yes" if abs(sd / pred - 1) <= 0.15 else "**no**"
        ok_rms = "yes" if abs(rms / pred - 1) <= 0.15 else "**no**"
        rows.append(f"| {name} | {key} | {len(errs)} | {fmt(mean)} | {fmt(pred)} | "
                    f"{fmt(statistics.fmean(r['fit'][key][1] for r in got))} | {fmt(sd)} | "
                    f"{sd / pred:.3f} [{lo:.2f}, {hi:.2f}] {ok} | {rms / pred:.3f} {ok_rms} | {within:.3f} | "
                    f"{fmt(type_a.get(key))} |")
    return rows


def wilson(c, n, z=1.959964):
    """95% interval of a binomial rate c/n."""
    p, d = c / n, 1 + z * z / n
    mid, half = (p + z * z / (2 * n)) / d, z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return max(0.0, mid - half), min(1.0, mid + half)


def expected_rates(m, k):
    p, f = PHI(m - k), PHI(-m - k)
    return {"PASS": p, "FAIL": f, "INCONCLUSIVE": 1 - p - f}


def counts(recs, key):
    c = {v: 0 for v in VERDICTS}
    for r in recs:
        c[r["verdict"].get(key, "INCONCLUSIVE") if key else r.get("overall", "INCONCLUSIVE")] += 1
    return c


def decision_rows(name, by_unit, report, limits, k):
    rows = []
    pred = {l["name"]: l for l in report["limits"]}
    for unit, recs in by_unit.items():
        if unit == "theta0":
            continue
        keys = list(pred) if unit == "nominal" else [unit.split()[0]]
        for key in keys:
            c, n = counts(recs, key), len(recs)
            bound, side = limits[key]
            truth = statistics.fmean(r["truth"][key] for r in recs)
            sigma = pred[key]["sigma"]
            if sigma is None:
                exp = {"PASS": 0.0, "FAIL": 0.0, "INCONCLUSIVE": 1.0}
                how = "undetermined: INCONCLUSIVE"
            else:
                m = side * (bound - truth) / sigma
                exp = expected_rates(m, k)
                how = f"m = {m:+.2f}"
            agree = all(lo - 5e-4 <= exp[v] <= hi + 5e-4 for v in VERDICTS for lo, hi in [wilson(c[v], n)])
            obs = " / ".join(f"{c[v] / n:.3f}" for v in VERDICTS)
            ex = " / ".join(f"{exp[v]:.3f}" for v in VERDICTS)
            # The same normal model at the sigma the fits gave (a noise term's sigma grows with the term).
            fitted = [r["fit"][key][1] for r in recs if r["fit"][key][0] is not None]
            local = "-"
            if sigma is not None and fitted:
                m_fit = side * (bound - truth) / statistics.fmean(fitted)
                local = f"m = {m_fit:+.2f}: " + " / ".join(f"{e:.3f}" for e in expected_rates(m_fit, k).values())
            rows.append(f"| {name} | {unit} | {key} | {n} | {how} | {ex} | {local} | {obs} | "
                        f"{'yes' if agree else '**no**'} |")
    return rows


def overall_rows(name, by_unit, report):
    recs = by_unit.get("nominal", [])
    if not recs:
        return []
    c, n = counts(recs, None), len(recs)
    und = {key: sum(r["verdict"].get(key) == "INCONCLUSIVE" for r in recs) / n for key in recs[0]["verdict"]}
    per = ", ".join(f"{k} {v:.3f}" for k, v in und.items())
    warn = sum(r["warnings"] > 0 for r in recs) / n
    k_rate = sum(r["K_shown"] for r in recs) / n
    kept = sum(bool(r.get("kept")) for r in recs) / n
    return [f"| {name} | {report.get('total_h', 0):.4g} h | {n} | {c['PASS'] / n:.3f} | {c['FAIL'] / n:.3f} | "
            f"{c['INCONCLUSIVE'] / n:.3f} | {per} | {warn:.3f} | {k_rate:.3f} | {kept:.3f} | "
            f"{fmt(report.get('needs_all_h'))} |"]


def summarize(plans, records_path, limits, k):
    recs = [json.loads(line) for line in open(records_path)] if os.path.exists(records_path) else []
    for r in recs:
        if "error" in r:
            print(f"refused: {r['plan_name']} {r['unit']} seed {r['seed']}: {r['error']}\n")
    recs = [r for r in recs if "error" not in r]
    print("## Sigmas: scatter of the fitted value about the truth\n")
    print("| plan | figure | runs | mean error | predicted sigma | mean fitted sigma | sd | sd / predicted [95%] "
          "within 15% | rms / predicted within 15% | \\|error\\| <= 2 fitted sigma | type A (plan check) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, p in plans.items():
        for unit in ("nominal", "theta0"):
            mine = [r for r in recs if r["plan_name"] == name and r["unit"] == unit]
            if mine:
                print("\n".join(sigma_rows(f"{name} {unit}", mine, p["predicted"], p["type_a"])))
    print("\n## Decisions: observed against predicted (PASS / FAIL / INCONCLUSIVE)\n")
    print("| plan | unit | limit | runs | truth | predicted | at the fits' mean sigma | observed | "
          "predicted within the observed 95% |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, p in plans.items():
        by_unit = {}
        for r in recs:
            if r["plan_name"] == name:
                by_unit.setdefault(r["unit"], []).append(r)
        print("\n".join(decision_rows(name, by_unit, p["report"], limits, k)))
    print("\n## At the nominal: overall verdicts\n")
    print("| plan | time | runs | PASS | FAIL | INCONCLUSIVE | INCONCLUSIVE per limit | spec warned | K shown | "
          "optional term kept | needs_all_h |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, p in plans.items():
        by_unit = {"nominal": [r for r in recs if r["plan_name"] == name and r["unit"] == "nominal"]}
        print("\n".join(overall_rows(name, by_unit, p["report"])))


def prepare(binary, work, names, rate_hz):
    """Each plan with its report, the predicted sigmas and plan check's type A
    (kept in WORK/plans.json: designing takes a while)."""
    cache = os.path.join(work, "plans.json")
    saved = json.load(open(cache)) if os.path.exists(cache) else {}
    plans = saved.get("plans", {}) if saved.get("rate_hz") == rate_hz else {}
    order = [n for n in ("short", "long", "shipped", "shipped_long") if n in names or
             (n == "shipped" and "shipped_long" in names)]
    for name in order:
        if name in plans:
            continue
        if name in ("shipped", "shipped_long"):
            path, report = base_design(binary, work, name, plans)
        else:
            path, report = design(binary, work, BUDGETS_H[name], rate_hz)
        chk, held_u = check(binary, path)
        if name == "shipped":
            report["limits"] = shipped_limits(chk)
        predicted = {l["name"]: l["sigma"] for l in report["limits"]}
        type_a = {key: e["type_a"] for key, e in chk.get("equipment", {}).items()}
        plans[name] = {"path": path, "report": report, "predicted": predicted, "type_a": type_a, "held_u": held_u}
    json.dump({"rate_hz": rate_hz, "plans": plans}, open(cache, "w"), indent=1)
    return {n: plans[n] for n in names}


def base_design(binary, work, name, plans):
    """The shipped plan as it is (its time and needs_all_h from `plan design --base` at its own 1.52 h), or
    (shipped_long) its stations with the durations `--base` chooses at that needs_all_h."""
    budget_h = BUDGETS_H["short"] if name == "shipped" else \
        math.ceil(plans["shipped"]["report"]["needs_all_h"] * 1e4) / 1e4
    out = os.path.join(work, f"base_{budget_h}.yaml")
    report = json.loads(gyrocal(binary, "plan", "design", "--spec", NOMINAL, "--limits", LIMITS, "--equipment",
                                EQUIPMENT, "--base", SHIPPED, "--budget-h", str(budget_h), "--out", out,
                                "--format", "json"))
    if name == "shipped":
        return SHIPPED, {"total_h": report["total_h"], "needs_all_h": report["needs_all_h"], "limits": []}
    return out, report


def shipped_limits(chk):
    """The shipped plan's predicted sigma per limit, from plan check (the same sigmas plan design uses)."""
    out = []
    for key in ("eps_K_ppm", "bias_deg_h", "N_deg_rt_h", "B_deg_h"):
        e = chk.get("equipment", {}).get(key, {}).get("combined")
        e = e if e is not None else chk["parameters"].get(key, chk["noise"].get(key, {})).get("sigma")
        out.append({"name": key, "sigma": e})
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--binary", default=os.environ.get("GYROCAL_BINARY", os.path.join(SRC, "build", "cli", "gyrocal")))
    ap.add_argument("--runs", type=int, default=200, help="runs of the nominal and theta0 units")
    ap.add_argument("--decision-runs", type=int, help="runs of each unit 1 sigma inside/outside (default --runs)")
    ap.add_argument("--long-runs", type=int, help="runs of each unit of the 10.1 h plan (default --runs)")
    ap.add_argument("--theta0-runs", type=int, help="runs of the theta0 units (default --runs)")
    ap.add_argument("--long-decisions", default="B_deg_h",
                    help="limits whose inside/outside units are run on the 10.1 h plan (the others share the "
                         "1.52 h plan's rate stations)")
    ap.add_argument("--plans", default="short,long,shipped,shipped_long")
    ap.add_argument("--jobs", type=int, default=2, help="processes at once (at most 2)")
    ap.add_argument("--sample-rate-hz", type=float, default=100)
    ap.add_argument("--work", default=os.path.join(tempfile.gettempdir(), "plan_design_mc"))
    ap.add_argument("--summary-only", action="store_true")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    names = a.plans.split(",")
    limits, k = limits_of(LIMITS)
    plans = prepare(a.binary, a.work, names, a.sample_rate_hz)
    nominal = yaml.safe_load(open(NOMINAL))["parameters"]
    nominal_theta = {key: nominal[key]["value"] for key in HELD}
    held_u = next(p["held_u"] for p in plans.values() if p["held_u"]) if any(p["held_u"] for p in plans.values()) else {}
    # plan check prints u to 4 digits; the plausible range a = u sqrt(3) is a round number (10 mrad).
    held_a = {key: float(f"{held_u[key] * math.sqrt(3):.3g}") for key in HELD}
    records = os.path.join(a.work, "records.jsonl")
    if not a.summary_only:
        jobs = []
        for name in names:
            runs = a.long_runs if name == "long" and a.long_runs else a.runs
            dec = min(runs, a.decision_runs or runs)
            keys = a.long_decisions.split(",") if name == "long" else None
            units = units_of(name, plans[name]["report"], limits, runs, min(runs, a.theta0_runs or runs), dec, keys)
            # Where the plan holds theta, about the held value (the distribution of its share); where it
            # determines theta (the shipped stations), over the plausible range itself, which the fit's
            # plausibility check enforces on a determined angle.
            center = nominal_theta if plans[name]["held_u"] else {key: 0.0 for key in HELD}
            jobs += jobs_of(name, plans[name]["path"], units, held_a, a.work, center)
        # The nominal units first, then theta0, then the decisions: a run cut short still has the sigmas.
        jobs.sort(key=lambda j: (j["unit"] != "nominal", j["unit"] != "theta0"))
        run_all(a.binary, jobs, list(limits), records, min(a.jobs, 2))
    print(f"theta_x, theta_y drawn uniform over +/- {held_a} mrad about the held value (0 where the plan "
          f"determines theta); coverage k = {k}\n")
    summarize(plans, records, limits, k)


if __name__ == "__main__":
    main()
