"""A throwaway PostGIS server for the tests that read circlecut's output back with it (Debian's
packages, which `make test` installs with apt): a cluster in a temporary folder, on a Unix socket
only, stopped and removed at the end. ``server()`` yields a function that runs one SQL statement and
returns its rows as text; it skips the test where PostGIS or root is missing."""

from __future__ import annotations

import contextlib
import os
import shutil
import subprocess
import tempfile
from collections.abc import Callable, Iterator

import pytest

PG_BIN = "/usr/lib/postgresql/15/bin"
CONTROL = "/usr/share/postgresql/15/extension/postgis.control"
PORT = "54331"


@contextlib.contextmanager
def server() -> Iterator[Callable[[str], str]]:
    if not (os.path.exists(os.path.join(PG_BIN, "initdb")) and os.path.exists(CONTROL)):
        pytest.skip("PostGIS is not installed (make test installs postgresql-15-postgis-3)")
    if os.geteuid() != 0 or shutil.which("runuser") is None:
        pytest.skip("a throwaway PostGIS cluster is started as the postgres user, which needs root")
    work = tempfile.mkdtemp(prefix="circlecut-postgis-")
    os.chmod(work, 0o777)
    data, log = os.path.join(work, "data"), os.path.join(work, "log")
    as_postgres = ["runuser", "-u", "postgres", "--"]
    try:
        subprocess.run(
            as_postgres + [f"{PG_BIN}/initdb", "-D", data, "-A", "trust", "-U", "postgres"],
            capture_output=True,
            check=True,
            timeout=120,
        )
        options = f"-k {work} -p {PORT} -c listen_addresses=''"
        subprocess.run(
            as_postgres + [f"{PG_BIN}/pg_ctl", "-D", data, "-o", options, "-l", log, "-w", "start"],
            capture_output=True,
            check=True,
            timeout=120,
        )

        def sql(statement: str) -> str:
            command = [f"{PG_BIN}/psql", "-h", work, "-p", PORT, "-d", "postgres", "-v", "ON_ERROR_STOP=1", "-qAt"]
            done = subprocess.run(as_postgres + command, input=statement, capture_output=True, text=True, timeout=120)
            if done.returncode != 0:
                raise RuntimeError(f"PostGIS: {done.stderr.strip()}")
            return done.stdout.strip()

        sql("CREATE EXTENSION postgis;")
        yield sql
    finally:
        subprocess.run(
            as_postgres + [f"{PG_BIN}/pg_ctl", "-D", data, "-m", "fast", "-w", "stop"], capture_output=True, timeout=120
        )
        shutil.rmtree(work, ignore_errors=True)
