"""Pictures through the renderer of `ratchet snapshot` (OSMesa), pixel for pixel."""
import matplotlib.image
import numpy as np
import pytest

import ratchet
from conftest import tiny_scene

pytestmark = pytest.mark.skipif(not ratchet.have_renderer, reason="built with RATCHET_BUILD_GL=OFF")


def png(path):
    return np.round(matplotlib.image.imread(str(path))[:, :, :3] * 255).astype(np.uint8)


@pytest.mark.parametrize("view,size", [("contacts", (240, 200)), ("loop", (320, 240))])
def test_simulation_render_is_ratchet_snapshot(cli, cli_run, tmp_path, view, size):
    sim = ratchet.Simulation.load_checkpoint(cli_run)  # with the series.csv beside it, as the CLI reads it
    img = sim.render(view, size, out=tmp_path / "py.png")
    assert img.shape == (size[1], size[0], 3) and img.dtype == np.uint8
    cli("snapshot", cli_run, "--view", view, "--size", f"{size[0]}x{size[1]}", "--out", tmp_path / "cli.png",
        "--quiet")
    assert np.array_equal(img, png(tmp_path / "cli.png"))
    assert np.array_equal(png(tmp_path / "py.png"), img)
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 10  # a picture, not a blank


def test_snapshot_of_a_scene_is_the_cli_one(cli, tmp_path):
    sets = {"particles.count": 60, "loading.t0": 500.0, "integration.integrator": "verlet"}
    img = ratchet.snapshot("base_n400", view="disks", size=128, cycles=1, sets=sets, color="rotation")
    args = []
    for k, v in sets.items():
        args += ["--set", f"{k}={ratchet._json_value(v)}"]
    cli("snapshot", "base_n400", "--view", "disks", "--size", "128", "--cycles", "1", "--color", "rotation",
        *args, "--out", tmp_path / "cli.png", "--quiet")
    assert np.array_equal(img, png(tmp_path / "cli.png"))


def test_a_live_simulation_renders_and_writes_png(tmp_path):
    sim = ratchet.Simulation(tiny_scene())
    sim.prepare()
    before = sim.render("disks", (96, 96))
    sim.run(1)
    after = sim.render("disks", (96, 96))
    assert not np.array_equal(before, after)  # the packing moved under the load
    ratchet.write_png(tmp_path / "a.png", after)
    assert np.array_equal(png(tmp_path / "a.png"), after)


def test_bad_views_and_sizes_give_the_cli_messages(cli, cli_run, tmp_path):
    sim = ratchet.Simulation.load_checkpoint(cli_run)
    cases = [(dict(view="nope"), ["--view", "nope"]), (dict(view="dashboard", size=(800, 600)),
             ["--view", "dashboard", "--size", "800x600"]), (dict(size="9"), ["--size", "9"]),
             (dict(color="pink"), ["--color", "pink"])]
    for kwargs, args in cases:
        with pytest.raises(ratchet.InputError) as e:
            sim.render(**kwargs)
        r = cli("snapshot", cli_run, *args, "--out", tmp_path / "x.png", check=False)
        assert r.returncode == 2
        assert r.stderr.strip() == "error: " + str(e.value)
