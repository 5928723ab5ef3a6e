"""ratchet.Scene: the CLI's parser, validation and messages."""
import json

import pytest

import ratchet
from conftest import TINY, sets_args


def cli_error(cli, *args):
    r = cli(*args, check=False)
    assert r.returncode == 2, r.stderr
    assert r.stderr.startswith("error: ")
    return r.stderr[len("error: "):].strip()


@pytest.mark.parametrize("key,value", [("loading.delta_sigma", -0.5), ("loading.delta_sgma", 0.3),
                                       ("integration.integrator", "rk4"), ("particles.count", 2.5),
                                       ("output.fields", "yes")])
def test_bad_key_raises_the_cli_message(cli, key, value):
    s = ratchet.Scene("two_disks")
    with pytest.raises(ValueError) as e:
        s[key] = value
    assert isinstance(e.value, ratchet.InputError)
    expected = cli_error(cli, "check", "two_disks", "--set", f"{key}={ratchet._json_value(value)}")
    assert str(e.value) == expected
    assert key in str(e.value)


def test_out_of_range_names_the_range():
    with pytest.raises(ValueError, match=r"loading\.delta_sigma = 9 is out of range: must be in \[0, 4\]"):
        ratchet.Scene("two_disks", {"loading.delta_sigma": 9})


def test_unknown_scene_and_checkpoint_give_the_cli_messages(cli, cli_run):
    with pytest.raises(ratchet.InputError) as e:
        ratchet.Scene("no_such_scene")
    assert str(e.value) == cli_error(cli, "check", "no_such_scene")
    with pytest.raises(ratchet.InputError) as e:
        ratchet.Scene(cli_run / "checkpoint.bin")
    assert "is a checkpoint, not a scene" in str(e.value)
    assert str(e.value) == cli_error(cli, "run", cli_run / "checkpoint.bin", "--out", cli_run.parent / "x")


def test_keys_read_back_as_the_cli_prints_them(cli):
    s = ratchet.Scene("base_n400", TINY)
    printed = json.loads(cli("check", "base_n400", *sets_args(TINY)).stdout)
    assert s.to_dict() == printed
    assert s["particles.count"] == 100 and s["integration.integrator"] == "verlet"
    s.set("loading.t0=1500")
    assert s["loading.t0"] == 1500.0
    with pytest.raises(KeyError):
        s["loading.nothing"]
    assert "contact.mu" in s.keys()


def test_from_json_validates():
    with pytest.raises(ratchet.InputError, match="mine.json"):
        ratchet.Scene.from_json('{"particles": {"count": 0}}', "mine.json")
    s = ratchet.Scene.from_dict({"name": "d", "particles": {"count": 7}})
    assert s["particles.count"] == 7 and s.name == "d"
    ts = s.time_scales()
    assert 0 < ts["dt"] <= ts["dt_bound"] and ts["steps_per_cycle"] > 0
