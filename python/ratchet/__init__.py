"""Ratchet from Python: scenes, simulations, pictures and the files of runs
and sweeps (docs/python.md).

    import ratchet
    scene = ratchet.Scene("ratcheting", {"loading.cycles": 3})
    sim = ratchet.Simulation(scene, out="out/py")     # the files of `ratchet run --out out/py`
    sim.prepare()
    for rec in sim.iter_cycles():                      # one dict per finished cycle
        print(rec["cycle"], rec["gamma_p"], rec["m_r"])
    run = ratchet.read_run("out/py")                   # DataFrames with units
"""
import csv
import json
import os
import warnings

import numpy as np

from . import _ratchet
from ._layout import ASSETS_RELATIVE
from ._scene_units import SCENE_UNITS

InputError = _ratchet.InputError
RunError = _ratchet.RunError
__version__ = _ratchet.version
have_renderer = _ratchet.have_renderer

__all__ = ["Scene", "Simulation", "InputError", "RunError", "read_run", "read_sweep", "snapshot", "write_png",
           "shipped_scenes", "units", "have_renderer"]


def _assets():
    """The shipped scenes' directory: $RATCHET_ASSETS, the installed tree beside
    this package, else the engine's own search (the source tree it was built from)."""
    if os.environ.get("RATCHET_ASSETS"):
        return None  # the engine checks it and names it in its messages
    if ASSETS_RELATIVE is not None:
        d = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ASSETS_RELATIVE))
        if os.path.isdir(os.path.join(d, "scenes")):
            return d
    return None


def shipped_scenes():
    """The names of the shipped scenes (assets/scenes/)."""
    d = _assets() or _ratchet.assets_dir()
    return sorted(f[:-5] for f in os.listdir(os.path.join(d, "scenes")) if f.endswith(".json"))


def _json_value(value):
    """A Python value as the value of `--set key=value` (JSON)."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return repr(float(value))  # shortest text that reads back to the same double
    if isinstance(value, os.PathLike):
        value = os.fspath(value)
    return json.dumps(value)


def _flatten(d, prefix=""):
    for k, v in d.items():
        if isinstance(v, dict):
            yield from _flatten(v, f"{prefix}{k}.")
        else:
            yield f"{prefix}{k}", v


class Scene:
    """A scene: a shipped name or a JSON file, read and checked as `ratchet run`
    reads it. Keys are "section.key" (docs/scenes.md); setting one goes through
    the same validation as `--set`, and a bad one raises InputError (a
    ValueError) with the command's message.

        s = ratchet.Scene("shakedown", {"loading.cycles": 4})
        s["loading.delta_sigma"] = 0.05
        s.set("integration.integrator=verlet")           # the --set syntax
    """

    def __init__(self, scene="ratcheting", sets=None):
        if isinstance(scene, _ratchet.CoreScene):
            self._core = scene.copy()
        else:
            self._core = _ratchet.CoreScene.load(os.fspath(scene), _assets())
        if sets:
            self.update(sets)

    @classmethod
    def from_json(cls, text, origin="scene"):
        """A scene from JSON text (messages start with `origin`)."""
        return cls(_ratchet.CoreScene.parse(text, origin))

    @classmethod
    def from_dict(cls, d, origin="scene"):
        return cls.from_json(json.dumps(d), origin)

    def set(self, key, value=None):
        """Sets one key (`set("loading.t0", 2000)`, or `set("loading.t0=2000")`
        as --set takes it); returns the scene."""
        if value is None and "=" in key:
            self._core.apply(key)
        else:
            self._core.apply(f"{key}={_json_value(value)}")
        return self

    def update(self, sets):
        """Several keys: a dict {key: value} or a list of "key=value" strings."""
        items = sets.items() if isinstance(sets, dict) else ((s, None) for s in sets)
        for k, v in items:
            self.set(k, v)
        return self

    def __setitem__(self, key, value):
        self.set(key, value)

    def __getitem__(self, key):
        node = self.to_dict()
        for part in key.split("."):
            if not isinstance(node, dict) or part not in node:
                raise KeyError(f"'{key}' is not a scene key (docs/scenes.md; keys: ratchet.Scene(...).keys())")
            node = node[part]
        return node

    def __contains__(self, key):
        try:
            self[key]
            return True
        except KeyError:
            return False

    def keys(self):
        return [k for k, _ in _flatten(self.to_dict())]

    def to_dict(self):
        """Every key with its value (defaults filled in), as scene.json holds them."""
        return json.loads(self._core.to_json())

    def to_json(self):
        return self._core.to_json()

    def validate(self):
        self._core.validate()
        return self

    def time_scales(self):
        """t_s, dt, its bound, steps per cycle, without building the sample."""
        return self._core.time_scales()

    def copy(self):
        return Scene(self._core)

    @property
    def name(self):
        return self["name"]

    def __repr__(self):
        return f"ratchet.Scene({self.name!r}: {self['particles.count']} disks, delta_sigma {self['loading.delta_sigma']})"


# ------------------------------------------------------------------ tables

def _have_pandas():
    try:
        import pandas  # noqa: F401
        return True
    except ImportError:
        return False


def _table(columns, units_map, as_pandas):
    """Columns (dict of numpy arrays) as a DataFrame whose attrs["units"] maps
    column to unit, or the dict itself with a "units" entry beside it."""
    u = {c: units_map[c] for c in columns if c in units_map}
    if as_pandas is None:
        as_pandas = _have_pandas()
    if as_pandas:
        import pandas as pd
        df = pd.DataFrame(columns)
        df.attrs["units"] = u
        return df
    return _Columns(columns, u)


class _Columns(dict):
    """A table as a dict of numpy arrays (no pandas): .units maps column to unit."""

    def __init__(self, columns, units_map):
        super().__init__(columns)
        self.units = units_map


def units(table):
    """The column -> unit map of a table from this package ("1": a pure number,
    "P0": in units of P0; docs/outputs.md#units)."""
    return table.attrs["units"] if hasattr(table, "attrs") else table.units


def _output_units():
    # The map summary.json carries (headless/output_units.h), for tables made without a summary.
    global _OUTPUT_UNITS
    if _OUTPUT_UNITS is None:
        _OUTPUT_UNITS = json.loads(_ratchet.output_units())
    return _OUTPUT_UNITS


_OUTPUT_UNITS = None


def _read_csv(path, as_pandas):
    if as_pandas:
        import pandas as pd
        # round_trip: pandas' default parser can miss the last bit of a %.17g number
        return {c: v.to_numpy() for c, v in pd.read_csv(path, float_precision="round_trip").items()}
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    cols = {}
    for k, name in enumerate(header):
        vals = [r[k] for r in body]
        for kind in (int, float):
            try:
                cols[name] = np.array([kind(v) for v in vals], dtype=np.int64 if kind is int else np.float64)
                break
            except ValueError:
                continue
        else:
            cols[name] = np.array(vals, dtype=object)
    return cols


class Run:
    """The files of a run directory (docs/outputs.md) as tables with units."""

    def __init__(self, path, as_pandas=None):
        self.path = os.fspath(path)
        if as_pandas is None:
            as_pandas = _have_pandas()
        if not os.path.isdir(self.path):
            raise InputError(f"'{self.path}' is not a directory: give a run directory (ratchet run SCENE --out DIR)")
        self.summary = None
        sp = os.path.join(self.path, "summary.json")
        if os.path.exists(sp):
            with open(sp) as f:
                self.summary = json.load(f)
        scene_path = os.path.join(self.path, "scene.json")
        if not os.path.exists(scene_path) and self.summary is None:
            raise InputError(f"'{self.path}' has neither scene.json nor summary.json: it is not a run directory")
        with open(scene_path if os.path.exists(scene_path) else sp) as f:
            s = json.load(f)
        self.scene = s if os.path.exists(scene_path) else s["scene"]
        um = (self.summary or {}).get("units") or _output_units()
        self.units = um
        self.tables = {}
        for name, unit_key in (("cycles", "cycles.csv"), ("series", "series.csv"), ("vortex", None),
                               ("vortex_lives", None), ("persistence", "persistence.csv")):
            p = os.path.join(self.path, f"{name}.csv")
            if os.path.exists(p):
                self.tables[name] = _table(_read_csv(p, as_pandas), um.get(unit_key, {}) if unit_key else {},
                                           as_pandas)
        self.cycles = self.tables.get("cycles")
        self.series = self.tables.get("series")
        if self.cycles is None:
            raise InputError(f"'{self.path}' has no cycles.csv: it is not a run directory")

    @property
    def p0(self):
        """P0 in N/m: scene.loading.p0 (in units of k_n) times contact.k_n."""
        return self.scene["loading"]["p0"] * self.scene["contact"]["k_n"]

    def __repr__(self):
        return f"ratchet.Run({self.path!r}: {len(self.cycles['cycle'])} cycles)"


def read_run(path, pandas=None):
    """A run directory: .cycles, .series (and .tables["vortex"], ...) as pandas
    DataFrames whose attrs["units"] give each column's unit, or dicts of numpy
    arrays with .units where pandas is absent (or pandas=False); .summary and
    .scene as dicts."""
    return Run(path, pandas)


class Sweep:
    """A sweep directory (docs/sweeps.md): .table (table.csv) with units, .sweep
    (sweep.json), and .run(k) the k-th run's directory as a Run."""

    # The table's columns taken from each run's summary.json (docs/outputs.md).
    _SUMMARY_UNITS = {"run": "1", "dir": "path", "n_disks": "1", "tangential": "1", "seed": "1", "status": "1",
                      "cycles": "1", "regime": "1", "rate": "1/cycle", "rate_error": "1/cycle", "gamma_r": "1",
                      "vortex_mean_cells": "1", "vortex_mean_lifetime": "cycle", "vortex_max_lifetime": "cycle",
                      "wall_clock_s": "s", "cpu_s": "s"}

    def __init__(self, path, as_pandas=None):
        self.path = os.fspath(path)
        self._as_pandas = _have_pandas() if as_pandas is None else as_pandas
        tp = os.path.join(self.path, "table.csv")
        if not os.path.exists(tp):
            raise InputError(f"'{self.path}' has no table.csv: give a sweep directory (ratchet sweep SWEEP.json --out DIR), "
                             f"or collect its runs first (ratchet sweep SWEEP.json --out {self.path} --collect)")
        self.sweep = None
        sj = os.path.join(self.path, "sweep.json")
        if os.path.exists(sj):
            with open(sj) as f:
                self.sweep = json.load(f)
        cols = _read_csv(tp, self._as_pandas)
        cycles_units = _output_units()["cycles.csv"]
        u = {}
        for c in cols:
            if c in self._SUMMARY_UNITS:
                u[c] = self._SUMMARY_UNITS[c]
            elif c in SCENE_UNITS:
                u[c] = SCENE_UNITS[c]
            elif c in cycles_units:
                u[c] = cycles_units[c]
        self.table = _table(cols, u, self._as_pandas)

    def run(self, k):
        """Run k of the table (its `run` column) as a Run."""
        runs = list(self.table["run"])
        dirs = list(self.table["dir"])
        if k not in runs:
            raise InputError(f"no run {k} in {self.path}/table.csv (runs {runs[0]} .. {runs[-1]})")
        d = dirs[runs.index(k)]
        return Run(d if os.path.isabs(d) else os.path.join(self.path, d), self._as_pandas)

    def __repr__(self):
        return f"ratchet.Sweep({self.path!r}: {len(self.table['run'])} runs)"


def read_sweep(path, pandas=None):
    """A sweep directory's table.csv with units (see Sweep)."""
    return Sweep(path, pandas)


# ------------------------------------------------------------------ simulation

def _size_text(size):
    if isinstance(size, (tuple, list)):
        return f"{int(size[0])}x{int(size[1])}"
    return str(size)


class Simulation:
    """A run of a scene through the protocol of docs/model.md §7.

    With `out`, it writes the run directory `ratchet run SCENE --out DIR` writes
    (scene.json, series.csv, cycles.csv, checkpoints, summary.json at the end
    of every run(); byte-identical CSV files), which `ratchet resume DIR` or
    Simulation.resume(DIR) continue. prepare() and run() release the GIL; Ctrl-C
    stops them (with a checkpoint and summary.json written, as on SIGINT)."""

    def __init__(self, scene, out=None, force=False):
        if isinstance(scene, (str, os.PathLike)):
            scene = Scene(scene)
        if isinstance(scene, _ratchet.CoreSimulation):
            self._core = scene
        else:
            self._core = _ratchet.CoreSimulation(scene._core, None if out is None else os.fspath(out), force)

    @classmethod
    def load_checkpoint(cls, path):
        """A simulation from a checkpoint file (or a run directory's
        checkpoint.bin), whole: it continues bit-exactly. Writes nothing."""
        path = os.fspath(path)
        if os.path.isdir(path):
            path = os.path.join(path, "checkpoint.bin")
        return cls(_ratchet.CoreSimulation.load(path))

    @classmethod
    def resume(cls, path):
        """`ratchet resume DIR`: the run directory cut back to its checkpoint;
        run() then appends, as an uninterrupted run would have written."""
        return cls(_ratchet.CoreSimulation.resume(os.fspath(path)))

    def prepare(self):
        """The isotropic compression to rest at P0 (GIL released)."""
        self._core.prepare()
        return self

    @property
    def prepared(self):
        return self._core.prepared

    def step(self):
        """One time step; True when it finished a cycle."""
        return self._core.step()

    def run(self, cycles=None):
        """`cycles` more cycles (default: up to the scene's loading.cycles), the
        GIL released; returns their records (dicts, the columns of cycles.csv)."""
        return self._core.run(cycles)

    def run_cycle(self):
        """To the end of the current cycle; returns its record."""
        return self._core.run_cycle()[0]

    def iter_cycles(self, cycles=None):
        """Yields each cycle's record as it is made: `cycles` more, or up to the
        scene's loading.cycles."""
        target = self.cycle + cycles if cycles is not None else self.scene["loading.cycles"]
        while self.cycle < target:
            yield self.run_cycle()

    __iter__ = iter_cycles

    def save_checkpoint(self, path=None):
        """Into the run directory (what `ratchet resume` reads) or into `path`."""
        self._core.save_checkpoint(None if path is None else os.fspath(path))

    def state(self, contacts=True):
        """The state now, in the input order of the disks, as numpy arrays (views
        on one copy taken from the engine, no further copies): x, y, r, phi, vx,
        vy, omega (m, rad, m/s, rad/s), z (contacts per disk), dx, dy (the last
        cycle's displacement, with output.fields), rattler; contacts, a
        structured array (i, j, fn, ft, nx, ny, cx, cy, sliding; j < 0: a wall);
        time, cycle, box (L1, L2), sigma, sigma_wall (N/m), p0."""
        return self._core.state(contacts)

    @property
    def cycles(self):
        """Every finished cycle (the rows of cycles.csv) as a table with units."""
        return _table(self._core.cycles(), _output_units()["cycles.csv"], None)

    @property
    def series(self):
        """The series samples taken by this object (the rows of series.csv;
        after load_checkpoint or resume, also those of the series.csv beside it)."""
        return _table(self._core.series(), _output_units()["series.csv"], None)

    @property
    def last_cycle(self):
        return self._core.last_cycle()

    @property
    def regime(self):
        """The regime so far and its rate (docs/model.md#regime)."""
        return self._core.regime()

    @property
    def scene(self):
        """The scene as it runs (a copy)."""
        return Scene.from_json(self._core.scene_json(), "simulation")

    def update_scene(self, scene):
        """Live changes between steps (the viewer's panels); the particle count,
        radii and seed cannot change."""
        self._core.update_scene(scene._core)

    cycle = property(lambda self: self._core.cycle, doc="completed cycles")
    time = property(lambda self: self._core.time, doc="s since cyclic loading began")
    step_in_cycle = property(lambda self: self._core.step_in_cycle)
    total_steps = property(lambda self: self._core.total_steps)
    state_hash = property(lambda self: self._core.state_hash, doc="summary.json's state_hash of the state now")
    scales = property(lambda self: self._core.scales, doc="t_s, dt, dt_bound, steps_per_cycle, omega_max")
    out = property(lambda self: self._core.out, doc="the run directory written, or None")

    def packing_state(self):
        return self._core.packing_state()

    def prepared_state(self):
        return self._core.prepared_state()

    def render(self, view="disks", size=(1024, 1024), color=None, magnification=0.0, out=None):
        """The picture `ratchet snapshot` draws of this state, as an (H, W, 3)
        uint8 array, rows top-down; with `out`, also written as a PNG."""
        _need_renderer()
        img = self._core.render(view, color or "", _size_text(size), float(magnification),
                                None if out is None else os.fspath(out))
        _note_missing(view, color, self._core.state(False))
        return img

    def __repr__(self):
        name = json.loads(self._core.scene_json())["name"]
        return f"ratchet.Simulation({name!r}, cycle {self.cycle}, out={self.out!r})"


def _need_renderer():
    if not _ratchet.have_renderer:
        raise RuntimeError("this ratchet module was built without the renderer (RATCHET_BUILD_GL=OFF); "
                           "use a build with it")


def _note_missing(view, color, state):
    if view == "vortex" or color == "vorticity" or color == "displacement":
        if len(state["dx"]) == 0:
            warnings.warn("the input has no per-cycle displacement field; run with output.fields = true, "
                          "and 1 cycle or more", stacklevel=3)


def snapshot(input, view="disks", size=(1024, 1024), color=None, magnification=0.0, cycles=0, sets=(), out=None):
    """`ratchet snapshot INPUT --view V --size WxH [--cycles N] [--set k=v ...] [--out FILE.png]`
    itself: INPUT a scene (prepared, then `cycles` cycles), checkpoint or run
    directory. Returns the picture as an (H, W, 3) uint8 array."""
    _need_renderer()
    if isinstance(sets, dict):
        sets = [f"{k}={_json_value(v)}" for k, v in sets.items()]
    return _ratchet.snapshot(os.fspath(input), view, color or "", _size_text(size), float(magnification), int(cycles),
                             list(sets), None if out is None else os.fspath(out))


def write_png(path, image):
    """An (H, W, 3) uint8 array as a PNG, by the writer of `ratchet snapshot`."""
    _need_renderer()
    a = np.ascontiguousarray(image, dtype=np.uint8)
    if a.ndim != 3 or a.shape[2] != 3:
        raise InputError(f"write_png: expected an (H, W, 3) uint8 array, not shape {a.shape}")
    _ratchet.write_png(os.fspath(path), a)
