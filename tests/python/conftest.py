"""Fixtures of the Python package's tests (ctest python_module): the ratchet
command they compare against, and a tiny scene that runs in a fraction of a
second (100 disks from scratch, t0 = 1000 t_s, Verlet)."""
import os
import subprocess

import pytest

import ratchet

# The overrides of every test run: small, fast, and the same for the CLI.
TINY = {"particles.count": 100, "loading.t0": 1000.0, "loading.cycles": 3,
        "integration.integrator": "verlet", "output.series_per_cycle": 20}


def tiny_scene(**more):
    s = ratchet.Scene("base_n400", TINY)
    s.update({k.replace("__", "."): v for k, v in more.items()})
    return s


def sets_args(scene_sets):
    args = []
    for k, v in scene_sets.items():
        args += ["--set", f"{k}={ratchet._json_value(v)}"]
    return args


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("RATCHET_CLI")
    if not path or not os.path.exists(path):
        pytest.fail("RATCHET_CLI must name the ratchet program (ctest sets it)")

    def run(*args, check=True):
        r = subprocess.run([path, *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"ratchet {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}")
        return r
    return run


@pytest.fixture(scope="session")
def cli_run(cli, tmp_path_factory):
    """The CLI's run of the tiny scene (3 cycles) into a directory."""
    d = tmp_path_factory.mktemp("cli") / "run"
    cli("run", "base_n400", *sets_args(TINY), "--out", d, "--quiet")
    return d
