"""read_run and read_sweep: the files as tables with units."""
import json

import numpy as np
import pytest

import ratchet
from conftest import TINY


def test_read_run_with_pandas(cli_run):
    run = ratchet.read_run(cli_run)
    u = ratchet.units(run.cycles)
    assert u["m_r"] == "P0" and u["rate"] == "1/cycle" and u["work"] == "J" and u["gamma_p"] == "1"
    assert ratchet.units(run.series)["sigma2"] == "N/m"
    assert list(run.cycles.cycle) == [1, 2, 3]
    assert run.summary["status"] == "finished" and run.scene["particles"]["count"] == 100
    assert run.p0 == pytest.approx(6e-4 * 2e6)
    # every column is there, and the same numbers as summary.json's late means
    assert set(run.cycles.columns) == set(run.summary["units"]["cycles.csv"])
    assert run.cycles.m_r.iloc[1:].mean() == pytest.approx(run.summary["late_means"]["m_r"], rel=1e-12)


def test_read_run_without_pandas_gives_the_same_numbers(cli_run):
    a = ratchet.read_run(cli_run)
    b = ratchet.read_run(cli_run, pandas=False)
    assert isinstance(b.cycles, dict) and b.cycles.units["m_r"] == "P0"
    for c in a.cycles.columns:
        # (the vortex-cell columns are nan without output.fields: nan equals nan here)
        assert np.array_equal(a.cycles[c].to_numpy(), b.cycles[c], equal_nan=True), c
    assert b.cycles["cycle"].dtype == np.int64


def test_read_run_refuses_what_is_not_a_run(tmp_path):
    with pytest.raises(ratchet.InputError, match="not a directory"):
        ratchet.read_run(tmp_path / "nothing")
    with pytest.raises(ratchet.InputError, match="not a run directory"):
        ratchet.read_run(tmp_path)


def test_read_sweep(cli, tmp_path):
    sweep = {"name": "tiny", "base": "base_n400",
             "set": {**TINY, "loading.cycles": 2},
             "grid": {"loading.delta_sigma": [0.1, 0.3]}}
    sj = tmp_path / "tiny.json"
    sj.write_text(json.dumps(sweep))
    cli("sweep", sj, "--out", tmp_path / "sw", "--jobs", "2")
    sw = ratchet.read_sweep(tmp_path / "sw")
    t = sw.table
    assert len(t) == 2 and sorted(t["loading.delta_sigma"]) == [0.1, 0.3]
    u = ratchet.units(t)
    assert u["loading.delta_sigma"] == "P0" and u["rate"] == "1/cycle" and u["m_r"] == "P0"
    r = sw.run(int(t.run.iloc[0]))
    assert len(r.cycles) == 2
    assert r.summary["regime"]["rate"] == pytest.approx(t.rate.iloc[0], rel=1e-9)
    with pytest.raises(ratchet.InputError, match="no table.csv"):
        ratchet.read_sweep(tmp_path)
