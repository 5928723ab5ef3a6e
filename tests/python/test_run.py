"""ratchet.Simulation: the same files as `ratchet run`, bit for bit; resume."""
import filecmp
import json
import math

import numpy as np
import pytest

import ratchet
from conftest import TINY, tiny_scene


def same_bytes(a, b):
    return filecmp.cmp(a, b, shallow=False)


@pytest.fixture(scope="module")
def py_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("py") / "run"
    sim = ratchet.Simulation(tiny_scene(), out=d)
    sim.prepare()
    records = list(sim.iter_cycles())
    return d, sim, records


def test_python_run_writes_the_cli_files(py_run, cli_run):
    d, sim, records = py_run
    assert [r["cycle"] for r in records] == [1, 2, 3]
    for f in ("cycles.csv", "series.csv", "scene.json"):
        assert same_bytes(d / f, cli_run / f), f
    py_summary = json.loads((d / "summary.json").read_text())
    cli_summary = json.loads((cli_run / "summary.json").read_text())
    assert py_summary["status"] == "finished"
    assert py_summary["state_hash"] == cli_summary["state_hash"] == sim.state_hash
    assert py_summary["regime"] == cli_summary["regime"]


def test_records_are_the_rows_of_cycles_csv(py_run):
    d, sim, records = py_run
    run = ratchet.read_run(d)
    for r in records:
        row = run.cycles[run.cycles.cycle == r["cycle"]].iloc[0]
        for k, v in r.items():
            # %.17g reads back to the same double; nan (the vortex-cell columns without fields) as nan
            assert row[k] == v or (math.isnan(row[k]) and math.isnan(v)), k
    assert np.array_equal(sim.cycles["gamma_p"].to_numpy(), run.cycles["gamma_p"].to_numpy())
    assert len(sim.series) == len(run.series) == 3 * TINY["output.series_per_cycle"]
    assert np.array_equal(sim.series["gamma"].to_numpy(), run.series["gamma"].to_numpy())


def test_resume_continues_bit_exactly(tmp_path, cli, cli_run):
    d = tmp_path / "run"
    sim = ratchet.Simulation(tiny_scene(), out=d)
    sim.prepare()
    sim.run(1)
    # a cycle interrupted halfway, as on Ctrl-C: the checkpoint holds it
    for _ in range(sim.scales["steps_per_cycle"] // 2):
        sim.step()
    sim.save_checkpoint()
    assert sim.step_in_cycle > 0
    while not sim.step():  # rows past the checkpoint, which resume must cut off
        pass
    assert sim.cycle == 2
    del sim
    # the CSV files ran on past the checkpoint: resume cuts them back
    resumed = ratchet.Simulation.resume(d)
    assert resumed.cycle == 1
    resumed.run()
    assert resumed.cycle == 3
    for f in ("cycles.csv", "series.csv"):
        assert same_bytes(d / f, cli_run / f), f
    # and the CLI continues a directory Python wrote
    d2 = tmp_path / "run2"
    s2 = ratchet.Simulation(tiny_scene(), out=d2)
    s2.prepare()
    s2.run(2)
    # not while the Simulation that writes it lives: it could write on
    busy = cli("resume", d2, "--quiet", check=False)
    assert busy.returncode == 2 and "is being written already" in busy.stderr, busy.stderr
    del s2
    cli("resume", d2, "--quiet")
    for f in ("cycles.csv", "series.csv"):
        assert same_bytes(d2 / f, cli_run / f), f


def test_run_directory_refuses_to_overwrite(py_run, tmp_path):
    d, _, _ = py_run  # its Simulation lives on in the fixture, and holds d
    with pytest.raises(ratchet.InputError, match="is being written already"):
        ratchet.Simulation(tiny_scene(), out=d, force=True)
    done = tmp_path / "done"
    sim = ratchet.Simulation(tiny_scene(loading__cycles=1), out=done)
    sim.prepare()
    sim.run()
    del sim
    with pytest.raises(ratchet.InputError, match="holds a run already"):
        ratchet.Simulation(tiny_scene(), out=done)


def test_step_before_prepare_and_bad_cycles():
    sim = ratchet.Simulation(tiny_scene())
    with pytest.raises(ratchet.InputError, match="prepare"):
        sim.step()
    sim.prepare()
    with pytest.raises(ratchet.InputError, match="cycles must be 0 or more"):
        sim.run(-1)
    assert sim.run(0) == [] and sim.cycle == 0
    rec = sim.run_cycle()
    assert rec["cycle"] == 1 and sim.cycle == 1 and sim.step_in_cycle == 0


def test_ctrl_c_stops_a_run_as_sigint_stops_ratchet_run(tmp_path, cli_run):
    import os
    import signal
    import threading
    d = tmp_path / "run"
    sim = ratchet.Simulation(tiny_scene(loading__cycles=3, loading__t0=4000.0), out=d)
    sim.prepare()
    threading.Timer(0.05, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
    with pytest.raises(KeyboardInterrupt):
        sim.run()
    assert sim.cycle < 3
    assert json.loads((d / "summary.json").read_text())["status"] == "interrupted"
    del sim
    # the checkpoint written on the way out continues to the same files as an
    # uninterrupted run (t0 differs from cli_run's, so compare with a fresh one)
    resumed = ratchet.Simulation.resume(d)
    resumed.run()
    ref = ratchet.Simulation(tiny_scene(loading__cycles=3, loading__t0=4000.0), out=tmp_path / "ref")
    ref.prepare()
    ref.run()
    for f in ("cycles.csv", "series.csv"):
        assert same_bytes(d / f, tmp_path / "ref" / f), f
