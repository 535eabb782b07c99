"""The fleet registry on PostgreSQL: a throw-away server (initdb, pg_ctl)
where PostgreSQL is installed, the same commands as on SQLite giving the
same output, and its transactions under concurrent writers and kill -9."""
import glob
import json
import os
import pwd
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

import pytest

sys.path.insert(0, os.path.dirname(__file__))
from test_fleet_commands import BINARY, copies, limits_file, lot, run, simulate_unit, yaml_params  # noqa: E402,F401


def server_program(name):
    found = sorted(glob.glob("/usr/lib/postgresql/*/bin/" + name))
    return found[-1] if found else shutil.which(name)


@pytest.fixture(scope="module")
def server():
    initdb, pg_ctl = server_program("initdb"), server_program("pg_ctl")
    if not initdb or not pg_ctl:
        pytest.skip("PostgreSQL is not installed (no initdb): the PostgreSQL registry is not tested here")
    base = tempfile.mkdtemp(prefix="gyrocal-pg-", dir="/tmp")
    os.chmod(base, 0o755)
    as_server = []
    if os.geteuid() == 0:  # initdb refuses root: the server runs as postgres
        try:
            pw = pwd.getpwnam("postgres")
        except KeyError:
            pytest.skip("running as root without a postgres user: the PostgreSQL registry is not tested here")
        os.chown(base, pw.pw_uid, pw.pw_gid)
        as_server = ["runuser", "-u", "postgres", "--"]
    data = os.path.join(base, "data")
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    subprocess.run(as_server + [initdb, "-D", data, "-A", "trust", "-U", "postgres", "-E", "UTF8", "--no-sync"],
                   check=True, capture_output=True)
    subprocess.run(as_server + [pg_ctl, "-D", data, "-w", "-l", os.path.join(base, "log"), "-o",
                                "-k %s -p %d -c listen_addresses='' -c fsync=off" % (base, port), "start"],
                   check=True, capture_output=True)
    yield {"host": base, "port": port, "bin": os.path.dirname(pg_ctl)}
    subprocess.run(as_server + [pg_ctl, "-D", data, "-m", "immediate", "stop"], capture_output=True)
    shutil.rmtree(base, ignore_errors=True)


_count = [0]


@pytest.fixture
def pg(server):
    """A fresh database on the server: its URL, and a query function."""
    _count[0] += 1
    name = "fleet%d" % _count[0]
    common = ["-h", server["host"], "-p", str(server["port"]), "-U", "postgres"]
    subprocess.run([os.path.join(server["bin"], "createdb"), *common, name], check=True, capture_output=True)

    def sql(query):
        r = subprocess.run([os.path.join(server["bin"], "psql"), *common, "-d", name, "-At", "-c", query],
                           check=True, capture_output=True, text=True)
        return [line.split("|") for line in r.stdout.splitlines()]
    return "postgresql:///%s?host=%s&port=%d&user=postgres" % (name, server["host"], server["port"]), sql


def test_the_same_commands_give_the_same_output_as_on_sqlite(lot, tmp_path, pg):
    url, sql = pg
    sqlite = "sqlite:%s" % (tmp_path / "f.db")
    limits = limits_file(tmp_path, 6.5)
    outputs = []
    for db in (sqlite, url):
        run("fleet", "add", "--db", db, "--lot", "A", *lot)
        lot_json = run("fleet", "lot", "--db", db, "--lot", "A", "--limits", limits, "--format", "json", check=False)
        assert lot_json.returncode == 1, lot_json.stderr
        history = run("fleet", "history", "--db", db, "--serial", "A03", "--format", "json").stdout
        outputs.append((json.loads(lot_json.stdout), json.loads(history), run("fleet", "list", "--db", db).stdout))
    assert outputs[0] == outputs[1]  # every number read back bit for bit
    assert sql("SELECT version FROM schema_version") == [["2"]]
    assert sql("SELECT count(*), count(DISTINCT spec_sha256) FROM calibrations") == [["8", "8"]]
    assert "already registered" in run("fleet", "add", "--db", url, lot[0]).stdout
    assert sql("SELECT count(*) FROM calibrations") == [["8"]]
    # The spec's bytes as they were.
    got = sql("SELECT encode(spec, 'hex') FROM calibrations WHERE id = 1")[0][0]
    assert bytes.fromhex(got) == open(lot[0], "rb").read()


def test_four_writers_at_once_on_postgresql(lot, tmp_path, pg):
    url, sql = pg
    specs = copies(lot, tmp_path, 24)
    procs = [subprocess.Popen([BINARY, "fleet", "add", "--db", url, *map(str, specs[:6] + specs[6 * w:6 * w + 6])],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for w in range(4)]
    for p in procs:
        _, err = p.communicate()
        assert p.returncode == 0, err
    assert sql("SELECT count(*), count(DISTINCT spec_sha256) FROM calibrations") == [["24", "24"]]
    assert sql("SELECT count(*) FROM parameters") == [[str(24 * len(yaml_params(specs[0])))]]


def test_kill_9_mid_add_on_postgresql(lot, tmp_path, pg):
    url, sql = pg
    specs = copies(lot, tmp_path, 150)
    run("fleet", "add", "--db", url, specs[0])
    p = subprocess.Popen([BINARY, "fleet", "add", "--db", url, *map(str, specs)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.time() + 60
    while time.time() < deadline and int(sql("SELECT count(*) FROM calibrations")[0][0]) < 20:
        time.sleep(0.005)
    p.send_signal(signal.SIGKILL)
    p.wait()
    n = int(sql("SELECT count(*) FROM calibrations")[0][0])
    assert 20 <= n < 150
    counts = {c for (c,) in sql("SELECT (SELECT count(*) FROM parameters p WHERE p.calibration_id = c.id) "
                                "FROM calibrations c")}
    assert counts == {str(len(yaml_params(specs[0])))}
    run("fleet", "add", "--db", url, *specs)
    assert sql("SELECT count(*) FROM calibrations") == [["150"]]


def test_an_unreachable_server_is_named_without_its_password(tmp_path, lot):
    r = run("fleet", "add", "--db", "postgresql://lab:secret@127.0.0.1:1/fleet", lot[0], check=False)
    assert r.returncode == 2 and "cannot connect to the PostgreSQL server" in r.stderr and "secret" not in r.stderr
