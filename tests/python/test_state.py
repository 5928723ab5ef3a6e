"""Simulation.state(): numpy arrays that match the checkpoints."""
import numpy as np
import pytest

import ratchet
from conftest import tiny_scene

FIELDS = ("x", "y", "r", "phi", "vx", "vy", "omega", "z")


@pytest.fixture(scope="module")
def sim():
    s = ratchet.Simulation(tiny_scene(output__fields=True))
    s.prepare()
    s.run(2)
    return s


def test_arrays_match_the_checkpoint(sim, tmp_path):
    ck = tmp_path / "state.bin"
    sim.save_checkpoint(ck)
    loaded = ratchet.Simulation.load_checkpoint(ck)
    a, b = sim.state(), loaded.state()
    for f in FIELDS + ("dx", "dy", "rattler"):
        assert a[f].dtype == b[f].dtype and np.array_equal(a[f], b[f]), f
    assert np.array_equal(a["contacts"], b["contacts"])
    assert a["box"] == b["box"] and a["time"] == b["time"] and a["cycle"] == b["cycle"] == 2
    assert loaded.state_hash == sim.state_hash
    # both continue alike, bit for bit
    assert sim.run(1) == loaded.run(1)
    assert loaded.state_hash == sim.state_hash


def test_arrays_match_the_cli_checkpoint(cli_run):
    # The CLI's run of the same scene ends in the same state as a Python run.
    s = ratchet.Simulation(tiny_scene())
    s.prepare()
    s.run()
    cli = ratchet.Simulation.load_checkpoint(cli_run)
    a, b = s.state(), cli.state()
    for f in FIELDS:
        assert np.array_equal(a[f], b[f]), f
    assert np.array_equal(a["contacts"], b["contacts"])


def test_arrays_are_views_in_input_order(sim):
    st = sim.state()
    n = 100
    for f in FIELDS:
        assert st[f].shape == (n,)
        assert not st[f].flags.owndata  # a view on the snapshot, no copy
    assert st["dx"].shape == (n,) and st["rattler"].dtype == np.uint8
    L1, L2 = st["box"]
    assert np.all(st["x"] - st["r"] > -0.1 * st["r"]) and np.all(st["x"] + st["r"] < L1 + 0.1 * st["r"])
    assert np.all(st["y"] > 0) and np.all(st["y"] < L2)
    c = st["contacts"]
    assert set(c.dtype.names) == {"i", "j", "fn", "ft", "nx", "ny", "cx", "cy", "sliding"}
    disk = c[c["j"] >= 0]
    assert len(disk) > n and np.all(disk["fn"] > 0)
    # z counts the touching disk-disk contacts of each disk
    z = np.bincount(np.concatenate([disk["i"], disk["j"]]), minlength=n)
    assert np.array_equal(z, st["z"])
    assert np.allclose(np.hypot(c["nx"], c["ny"]), 1.0)
    # contact points lie between the two centres
    x, y = st["x"], st["y"]
    t = ((disk["cx"] - x[disk["j"]]) * (x[disk["i"]] - x[disk["j"]]) +
         (disk["cy"] - y[disk["j"]]) * (y[disk["i"]] - y[disk["j"]])) / \
        ((x[disk["i"]] - x[disk["j"]]) ** 2 + (y[disk["i"]] - y[disk["j"]]) ** 2)
    assert np.all((t > 0) & (t < 1))
    # the input order: the radii are those the scene's seed gives, not the engine's internal order
    fresh = ratchet.Simulation(tiny_scene(output__fields=True)).state()
    assert np.array_equal(fresh["r"], st["r"])
