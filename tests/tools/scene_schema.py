#!/usr/bin/python3
"""The scene's JSON Schema (`ratchet schema`) against the parser (`ratchet check`).

Every shipped scene must be strict JSON and valid under the schema; every
sweep's `set`, `list` entries and `grid` values must be valid fragments of a
scene; a set of scenes, bad and good, must get the same verdict from the schema
and from the parser; and the schema's defaults must be what the parser fills in.

usage: scene_schema.py RATCHET SOURCE_DIR
"""
import json
import pathlib
import subprocess
import sys
import tempfile

try:
    import jsonschema
except ImportError:
    sys.exit("python3-jsonschema is missing: scripts/setup.sh installs it (apt-get install python3-jsonschema)")

ratchet, source = sys.argv[1], pathlib.Path(sys.argv[2])
failures = []


def fail(message):
    failures.append(message)
    print("FAIL:", message)


schema = json.loads(subprocess.run([ratchet, "schema"], check=True, capture_output=True, text=True).stdout)
jsonschema.Draft7Validator.check_schema(schema)
validator = jsonschema.Draft7Validator(schema)


def schema_errors(doc):
    return [f"{'.'.join(map(str, e.path)) or '<top>'}: {e.message}" for e in validator.iter_errors(doc)]


def parser_check(text, workdir):
    path = pathlib.Path(workdir) / "scene.json"
    path.write_text(text)
    return subprocess.run([ratchet, "check", str(path)], capture_output=True, text=True)


def nested(dotted):
    """{"a.b": v} -> {"a": {"b": v}}, as ratchet sweep applies `set`."""
    doc = {}
    for key, value in dotted.items():
        *sections, last = key.split(".")
        node = doc
        for s in sections:
            node = node.setdefault(s, {})
        node[last] = value
    return doc


# Shipped scenes: strict JSON (json.load refuses comments), valid, and read by the parser.
scenes = sorted((source / "assets" / "scenes").rglob("*.json"))
if len(scenes) < 5:
    fail(f"expected the shipped scenes in {source}/assets/scenes, found {len(scenes)}")
for path in scenes:
    try:
        doc = json.loads(path.read_text())
    except json.JSONDecodeError as e:
        fail(f"{path.name} is not strict JSON: {e}")
        continue
    for err in schema_errors(doc):
        fail(f"{path.name}: {err}")
    r = subprocess.run([ratchet, "check", str(path)], capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"{path.name}: ratchet check exit {r.returncode}: {r.stderr.strip()}")

# Sweeps: each override set is a fragment of a scene.
sweeps = sorted((source / "assets" / "sweeps").glob("*.json"))
fragments = 0
for path in sweeps:
    try:
        sweep = json.loads(path.read_text())
    except json.JSONDecodeError as e:
        fail(f"{path.name} is not strict JSON: {e}")
        continue
    overlays = [("set", sweep.get("set", {}))]
    overlays += [(f"list[{i}]", entry) for i, entry in enumerate(sweep.get("list", []))]
    for axis, values in sweep.get("grid", {}).items():
        for i, v in enumerate(values):
            overlays.append((f"grid.{axis}[{i}]", v if isinstance(v, dict) else {axis: v}))
    for where, overlay in overlays:
        fragments += 1
        for err in schema_errors(nested(overlay)):
            fail(f"{path.name} {where}: {err}")
if fragments < 20:
    fail(f"only {fragments} sweep fragments found in {source}/assets/sweeps")

# Agreement on scenes the schema can judge (both verdicts are stated, so a
# schema or parser that accepts everything fails here).
cases = [
    ("empty object", "{}", True),
    ("comments in a user file", '// a comment\n{"loading": {"cycles": 2} /* inline */}', True),
    ("count written as 1e3", '{"particles": {"count": 1e3}}', True),
    ("integer for a real", '{"contact": {"mu": 1}}', True),
    ("range ends", '{"loading": {"p0": 0.1, "delta_sigma": 0}, "integration": {"dt_fraction": 1}}', True),
    ("enum value", '{"integration": {"integrator": "verlet", "disk_order": "input"}}', True),
    ("unknown top-level key", '{"loadng": {}}', False),
    ("unknown key in a section", '{"loading": {"cycels": 3}}', False),
    ("misplaced key", '{"loading": {"mu": 0.2}}', False),
    ("section not an object", '{"contact": 3}', False),
    ("scene not an object", '[1, 2]', False),
    ("string for a number", '{"contact": {"mu": "0.1"}}', False),
    ("bool for a number", '{"contact": {"k_n": true}}', False),
    ("number for a bool", '{"output": {"fields": 1}}', False),
    ("fractional count", '{"particles": {"count": 3.5}}', False),
    ("count zero", '{"particles": {"count": 0}}', False),
    ("count above the limit", '{"particles": {"count": 2000001}}', False),
    ("negative seed", '{"particles": {"seed": -1}}', False),
    ("p0 zero (open end)", '{"loading": {"p0": 0}}', False),
    ("p0 above 0.1", '{"loading": {"p0": 0.11}}', False),
    ("dt_fraction above 1", '{"integration": {"dt_fraction": 1.01}}', False),
    ("negative damping time", '{"contact": {"inv_gamma_n": -1}}', False),
    ("negative cycles", '{"loading": {"cycles": -1}}', False),
    ("threads above 256", '{"integration": {"threads": 257}}', False),
    ("integrator not in the list", '{"integration": {"integrator": "rk4"}}', False),
    ("tangential law not a string", '{"contact": {"tangential": 1}}', False),
    ("name with a slash", '{"name": "a/b"}', False),
    ("name ..", '{"name": ".."}', False),
    ("empty name", '{"name": ""}', False),
    ("accel_sigmas below sqrt(3)", '{"analysis": {"accel_sigmas": 1.5}}', False),
    ("samples_per_cycle below 16", '{"analysis": {"samples_per_cycle": 8}}', False),
]
with tempfile.TemporaryDirectory() as tmp:
    for label, text, expected in cases:
        r = parser_check(text, tmp)
        parser_ok = r.returncode == 0
        if not parser_ok and (r.returncode != 2 or "error:" not in r.stderr):
            fail(f"{label}: the parser should refuse with exit 2 and an error, got {r.returncode}: {r.stderr!r}")
        # A schema validates parsed JSON: the comments are the parser's business.
        strict = "\n".join(l for l in text.splitlines() if not l.startswith("//")).replace("/* inline */", "")
        errs = schema_errors(json.loads(strict))
        schema_ok = not errs
        if parser_ok != expected or schema_ok != expected:
            fail(f"{label}: expected {'valid' if expected else 'invalid'}; parser says "
                 f"{'valid' if parser_ok else 'invalid: ' + r.stderr.strip()}, schema says "
                 f"{'valid' if schema_ok else 'invalid: ' + '; '.join(errs)}")

    # What the schema cannot say (its description names it): the parser refuses it.
    r = parser_check('{"particles": {"radius_min": 1.0, "radius_max": 1.0}}', tmp)
    if r.returncode != 2 or "radius_min must be < radius_max" not in r.stderr:
        fail(f"radius_min = radius_max should be refused by the parser: {r.returncode} {r.stderr!r}")

    # Defaults: what the parser fills into {} is what the schema says.
    filled = json.loads(parser_check("{}", tmp).stdout)
    compared = 0
    for section, props in schema["properties"].items():
        if "properties" not in props:
            if filled.get(section) != props.get("default"):
                fail(f"default of {section}: parser {filled.get(section)!r}, schema {props.get('default')!r}")
            compared += 1
            continue
        for key, p in props["properties"].items():
            compared += 1
            if "default" not in p:
                fail(f"{section}.{key} has no default in the schema")
            elif filled[section][key] != p["default"]:
                fail(f"default of {section}.{key}: parser {filled[section][key]!r}, schema {p['default']!r}")
    # Every key the parser writes is in the schema, and no other.
    parser_keys = {(s, k) for s, v in filled.items() if isinstance(v, dict) for k in v}
    schema_keys = {(s, k) for s, v in schema["properties"].items() for k in v.get("properties", {})}
    if parser_keys != schema_keys:
        fail(f"keys differ: only in the parser {sorted(parser_keys - schema_keys)}, "
             f"only in the schema {sorted(schema_keys - parser_keys)}")

print(f"{len(scenes)} scenes, {fragments} sweep fragments, {len(cases)} agreement cases, {compared} defaults")
sys.exit(1 if failures else 0)
