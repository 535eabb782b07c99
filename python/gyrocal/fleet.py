"""gyrocal.fleet: many calibrations at once on Dask, each into the fleet
registry (docs/fleet.md).

    from gyrocal.fleet import calibrate_many
    results = calibrate_many([{"plan": "p.yaml", "data": "u1.csv", "serial": "U1", "lot": "L7"}, ...],
                             db="sqlite:fleet.db")

Each job is one `gyrocal fit` on a dask.distributed worker; as each
finishes, its spec goes to the registry (`gyrocal fleet add`), or its error
(`gyrocal fleet add-failure`). Dask schedules, and reruns a job whose worker
died; the registry keeps one row per unit and data files, so a rerun adds
none. The program is GYROCAL_BINARY, else `gyrocal` on PATH.
"""

import os
import shutil
import subprocess
import sys
import tempfile

__all__ = ["calibrate_many", "read_jobs", "JobsError"]

_REQUIRED = ("plan", "data", "serial")
_OPTIONAL = ("lot", "model", "test_date", "nominal")


def _binary(binary=None):
    path = binary or os.environ.get("GYROCAL_BINARY") or shutil.which("gyrocal")
    if not path:
        raise FileNotFoundError("the gyrocal program: set GYROCAL_BINARY or put gyrocal on PATH")
    return path


def _jobs(jobs):
    """The jobs as dicts of text, checked before any work."""
    if hasattr(jobs, "to_dict") and hasattr(jobs, "columns"):  # a DataFrame
        jobs = jobs.to_dict("records")
    out = []
    for i, job in enumerate(jobs):
        if not isinstance(job, dict):
            raise TypeError("job %d: a dict {plan, data, serial, lot}, not %s" % (i, type(job).__name__))
        missing = [k for k in _REQUIRED if not job.get(k)]
        if missing:
            raise ValueError("job %d: no %s" % (i, ", ".join(missing)))
        unknown = sorted(set(job) - set(_REQUIRED) - set(_OPTIONAL))
        if unknown:
            raise ValueError("job %d: unknown key %s (known: %s)" % (i, ", ".join(unknown),
                                                                   ", ".join(_REQUIRED + _OPTIONAL)))
        j = {k: str(job[k]) for k in _REQUIRED + _OPTIONAL if job.get(k) is not None and job.get(k) == job.get(k)}
        for k in ("plan", "data", "nominal"):
            if k in j:
                j[k] = os.path.abspath(j[k])
        out.append(j)
    return out


class JobsError(ValueError):
    """A jobs file that cannot be run: "FILE:LINE: problem" (LINE 0: the file)."""

    def __init__(self, path, line, problem):
        super().__init__("%s:%d: %s" % (path, line, problem) if line else "%s: %s" % (path, problem))


def read_jobs(path):
    """A jobs CSV (a header plan,data,serial[,lot,model,test_date,nominal]) as dicts,
    checked whole before any work: JobsError names the file and line of a
    missing or unknown column, an empty plan, data or serial, a row longer
    than the header, and a file without jobs."""
    import csv
    try:
        f = open(path, newline="")
    except OSError as e:
        raise JobsError(path, 0, "cannot read the jobs file: %s" % (e.strerror or e)) from None
    with f:
        reader = csv.DictReader(f)
        header = [h.strip() for h in (reader.fieldnames or [])]
        if not header:
            raise JobsError(path, 1, "no header (plan,data,serial[,lot,model,test_date,nominal]); no jobs")
        reader.fieldnames = header
        missing = [k for k in _REQUIRED if k not in header]
        if missing:
            raise JobsError(path, 1, "no column %s (the header needs plan,data,serial)" % ", ".join(missing))
        unknown = [k for k in header if k not in _REQUIRED + _OPTIONAL]
        if unknown:
            raise JobsError(path, 1, "unknown column %s (known: %s)" % (", ".join(repr(k) for k in unknown),
                                                                         ", ".join(_REQUIRED + _OPTIONAL)))
        jobs = []
        for row in reader:
            line = reader.line_num
            if None in row:
                raise JobsError(path, line, "more fields than the header's %d" % len(header))
            if all(v in (None, "") for v in row.values()):
                continue  # a blank line
            empty = [k for k in _REQUIRED if not (row.get(k) or "").strip()]
            if empty:
                raise JobsError(path, line, "empty %s" % ", ".join(empty))
            jobs.append({k: v for k, v in row.items() if v not in (None, "")})
    if not jobs:
        raise JobsError(path, 0, "no jobs (a header and no rows)")
    return jobs


def _fit(job, binary):
    """On a worker: one fit; the spec's bytes, or the program's error."""
    with tempfile.TemporaryDirectory(prefix="gyrocal-job-") as tmp:
        spec = os.path.join(tmp, "spec.yaml")
        cmd = [binary, "fit", "--plan", job["plan"], "--data", job["data"], "--out", spec, "--serial", job["serial"]]
        if "model" in job:
            cmd += ["--model", job["model"]]
        if "test_date" in job:
            cmd += ["--test-date", job["test_date"]]
        if "nominal" in job:
            cmd += ["--nominal", job["nominal"]]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            return {"ok": False, "error": r.stderr.strip() or "gyrocal fit exited %d" % r.returncode}
        with open(spec, "rb") as f:
            return {"ok": True, "spec": f.read()}


def _register(i, job, outcome, db, binary, spec_dir):
    """On the client, as a job finishes: its spec or its error into the registry."""
    lot = ["--lot", job["lot"]] if "lot" in job else []
    if outcome["ok"]:
        spec = os.path.join(spec_dir, "job-%d.yaml" % i)
        with open(spec, "wb") as f:
            f.write(outcome["spec"])
        r = subprocess.run([binary, "fleet", "add", "--db", db, *lot, spec], capture_output=True, text=True)
        if r.returncode == 0:
            status = "added" if r.stdout.startswith("added") else "already registered"
            return {"serial": job["serial"], "status": status, "message": r.stdout.strip()}
        outcome = {"ok": False, "error": r.stderr.strip()}
    subprocess.run([binary, "fleet", "add-failure", "--db", db, "--serial", job["serial"], *lot, "--job-plan",
                    job["plan"], "--job-data", job["data"], "--error", outcome["error"]],
                   check=True, capture_output=True, text=True)
    return {"serial": job["serial"], "status": "failed", "message": outcome["error"]}


def _show_progress(done, total, serial, status, bar):
    """One job's end on stderr: a bar redrawn in place in a terminal, else a line."""
    if not bar:
        print("calibrate_many: %d/%d %s %s" % (done, total, serial, status), file=sys.stderr)
        return
    width = 30
    filled = width * done // total
    sys.stderr.write("\rcalibrate_many [%s%s] %d/%d  %s %s\x1b[K" % ("#" * filled, "." * (width - filled), done,
                                                                    total, serial, status))
    if done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def calibrate_many(jobs, db, client=None, workers=None, binary=None, progress=None):
    """Fits every job on a dask.distributed client and registers each result
    as it finishes. jobs: dicts (or a DataFrame) with plan, data, serial and
    optionally lot, model, test_date and nominal (the fit's --nominal).
    db: the registry URL (sqlite:PATH); one that cannot be opened raises
    ValueError before any fit.
    client: a distributed.Client (a scheduler's address works the same);
    None makes a LocalCluster of `workers` processes (default: the cores).
    progress: each job's end on stderr, a bar in a terminal (None: only
    there, quiet in pipes and CI; True: a line a job where there is no
    terminal).
    Returns one dict per job, in the jobs' order: serial, status (added,
    already registered, failed) and the program's message."""
    from distributed import Client, LocalCluster, as_completed
    jobs, binary = _jobs(jobs), _binary(binary)
    # The registry before any fit: one that cannot be opened would fail
    # every job's registration after its work.
    r = subprocess.run([binary, "fleet", "init", "--db", db], capture_output=True, text=True)
    if r.returncode != 0:
        raise ValueError(r.stderr.strip() or "gyrocal fleet init exited %d" % r.returncode)
    own = client is None
    if own:
        cluster = LocalCluster(n_workers=workers or os.cpu_count(), threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    try:
        futures = {client.submit(_fit, job, binary, pure=False): i for i, job in enumerate(jobs)}
        results = [None] * len(jobs)
        tty = sys.stderr.isatty() and not os.environ.get("CI")
        with tempfile.TemporaryDirectory(prefix="gyrocal-specs-") as spec_dir:
            for done, (future, outcome) in enumerate(as_completed(futures, with_results=True), 1):
                i = futures[future]
                results[i] = _register(i, jobs[i], outcome, db, binary, spec_dir)
                if progress or (progress is None and tty):
                    _show_progress(done, len(jobs), jobs[i]["serial"], results[i]["status"], tty)
        return results
    finally:
        if own:
            client.close()
            cluster.close()


def _main(argv):
    import argparse
    p = argparse.ArgumentParser(prog="python3 -m gyrocal.fleet",
                                description="calibrate: fit every job of a jobs CSV on Dask into the registry")
    sub = p.add_subparsers(dest="command", required=True)
    c = sub.add_parser("calibrate")
    c.add_argument("--jobs", required=True, help="CSV: plan,data,serial[,lot,model,test_date,nominal]")
    c.add_argument("--db", required=True, help="the registry: sqlite:PATH")
    c.add_argument("--workers", type=int, help="LocalCluster workers (default: the cores)")
    c.add_argument("--scheduler", help="a dask scheduler's address, tcp://host:8786")
    a = p.parse_args(argv)
    try:
        jobs = _jobs(read_jobs(a.jobs))
    except ValueError as e:  # JobsError included: nothing run, nothing written
        print("gyrocal: %s" % e, file=sys.stderr)
        return 2
    try:
        import distributed  # noqa: F401 (imported here to say what is missing)
    except ImportError as e:
        print("gyrocal: fleet calibrate needs the Python module 'distributed' (Dask): %s; "
              "pip install distributed" % e, file=sys.stderr)
        return 2
    client = None
    if a.scheduler:
        from distributed import Client
        try:
            client = Client(a.scheduler, timeout="10s")
        except (OSError, TimeoutError) as e:
            print("gyrocal: --scheduler %s: cannot reach the Dask scheduler (%s); nothing run" % (a.scheduler, e),
                  file=sys.stderr)
            return 2
    try:
        results = calibrate_many(jobs, a.db, client=client, workers=a.workers)
    except ValueError as e:  # the registry refused before any fit
        print("gyrocal: %s" % e, file=sys.stderr)
        return 2
    failed = [r for r in results if r["status"] == "failed"]
    for r in failed:
        print("failed: %s: %s" % (r["serial"], r["message"]), file=sys.stderr)
    return 1 if failed else 0

if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))
