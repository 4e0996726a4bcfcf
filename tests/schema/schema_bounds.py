"""For every numeric key of the parameter tables (the committed JSON Schema's model, run,
steady-state, slurry-run and scenario keys), a value just outside its bound: the schema
(python3-jsonschema) refuses it, and so does `sweep` (exit 2, naming the key's path), so that
no schema-valid value lies outside the engine's range there. The bound itself (an inclusive
one, or just inside an exclusive one) is valid in the schema and taken by `sweep` (unless the
engine's end there is relative to another key: RELATIVE), so no schema bound is looser than
the engine's. Every key has a description that ends its words (no "in (0, ") and every
numeric key a bound. `sweep run --dry-run --dot` checks a study without measuring anything.
    schema_bounds.py SWEEP STUDY_SCHEMA"""
import copy
import json
import os
import re
import subprocess
import sys
import tempfile

import jsonschema

sweep, schema_path = sys.argv[1], sys.argv[2]
schema = json.load(open(schema_path))
validator = jsonschema.validators.validator_for(schema)(schema)
defs = schema["$defs"]

CROWD = {"name": "bounds", "kind": "grid", "axes": {"v0": [0.1]},
         "model": {"R_over_d": 4},
         "run": {"steady_state": False, "equilibration_time": 1, "measurement_time": 1}}
STEADY = {"name": "bounds", "kind": "grid", "axes": {"v0": [0.1]}, "model": {"R_over_d": 4},
          "run": {"steady_state": {}, "measurement_time": 1}}
DRUM = {"name": "bounds", "kind": "grid", "axes": {"Cv": [0.02]},
        "scenario": {"kind": "drum", "D": 0.1, "rpm": 10, "packing": 0.8}, "run": {}}
DAM = {"name": "bounds", "kind": "grid", "axes": {"Cv": [0.02]},
       "scenario": {"kind": "incline_dam"},
       "run": {"equilibration_time": 0.1, "measurement_time": 0.1}}

# (block, its properties, a study, where the key goes in it)
steady_props = defs["crowd_run"]["properties"]["steady_state"]["anyOf"][1]["properties"]
drum_props, dam_props = (k["properties"] for k in defs["scenario"]["oneOf"])
blocks = [
    ("model", defs["model"]["properties"], CROWD, ["model"]),
    ("run", defs["crowd_run"]["properties"], CROWD, ["run"]),
    ("steady_state", steady_props, STEADY, ["run", "steady_state"]),
    ("slurry run", defs["slurry_run"]["properties"], DRUM, ["run"]),
    ("drum", drum_props, DRUM, ["scenario"]),
    ("incline_dam", dam_props, DAM, ["scenario"]),
]

SAME = {"R_over_d": "R", "h_over_d": "h"}
# Keys whose lower end in the engine is relative to other keys (R >= d, measurement_time >=
# sample_interval, D >= 10 d, a fill that gives no grain, a dam lower than d): the schema
# keeps the absolute part, so the value just inside it is refused by sweep, rightly.
RELATIVE = {("model", "R"), ("model", "h"), ("run", "measurement_time"),
            ("steady_state", "window"), ("steady_state", "max_time"),
            ("slurry run", "measurement_time"), ("slurry run", "sample_interval"),
            ("drum", "D"), ("drum", "fill"), ("incline_dam", "H_over_h"), ("incline_dam", "flow_height"), ("incline_dam", "release_length"),
            ("incline_dam", "run_length"), ("incline_dam", "runout_length"),
            ("slurry run", "max_turns"), ("slurry run", "window_turns")}
# Keys of the model block that only slurry runs take (the grain contact law): tried on a drum.
SLURRY_MODEL = {"restitution", "friction", "wall_friction", "kt_over_kn"}
INCLINE_RUN = {"equilibration_time", "measurement_time", "surface_bins"}
failures = []
checked = 0


def outside(s):
    """Values just outside each bound of a property, and the inclusive bounds themselves."""
    whole = s.get("type") == "integer"
    out, inside = [], []
    step = lambda x: 1 if whole else max(1e-6, 1e-6 * abs(x))
    if "minimum" in s:
        out.append(s["minimum"] - step(s["minimum"]))
        inside.append((s["minimum"], "lower"))
    if "exclusiveMinimum" in s:
        out.append(s["exclusiveMinimum"])
        inside.append((s["exclusiveMinimum"] + step(s["exclusiveMinimum"]), "lower"))
    if "maximum" in s and s["maximum"] < 2**31 - 1:
        out.append(s["maximum"] + step(s["maximum"]))
        inside.append((s["maximum"], "upper"))
    if "exclusiveMaximum" in s:
        out.append(s["exclusiveMaximum"])
        inside.append((s["exclusiveMaximum"] - step(s["exclusiveMaximum"]), "upper"))
    return out, inside


def sweep_on(tmp, doc):
    """`sweep run --dry-run --dot` on the study: parsed and checked, nothing measured."""
    path = os.path.join(tmp, "study.json")
    with open(path, "w") as f:
        json.dump(doc, f)
    done = subprocess.run([sweep, "run", path, "--db", os.path.join(tmp, "x.db"), "--dry-run",
                           "--dot"], capture_output=True, text=True, timeout=60)
    return done.returncode, done.stderr


def with_value(study, where, key, value):
    doc = copy.deepcopy(study)
    target = doc
    for part in where:
        target = target.setdefault(part, {})
    target[key] = value
    if where == ["scenario"] and key == "Fr":
        doc["scenario"].pop("rpm", None)  # rpm or Fr, not both
    return doc


with tempfile.TemporaryDirectory(prefix="sweep-bounds-") as tmp:
    for block, props, study, where in blocks:
        for key, s in props.items():
            text = s.get("description", "")
            if key not in ("kind", "steady_state") and (not text or re.search(r"[(\[,] *$", text)):
                failures.append(f"{block}/{key}: description missing or cut off: {text!r}")
            if s.get("type") not in ("number", "integer"):
                continue
            values, inside = outside(s)
            if not values:
                failures.append(f"{block}/{key}: a number without a bound")
            key_study = DRUM if block == "model" and key in SLURRY_MODEL else study
            # A drum's windows are in turns: the windows in seconds are the incline's keys.
            if block == "slurry run" and key in INCLINE_RUN:
                key_study = DAM
            pointer = "/" + "/".join(where + [key])
            # sweep names a per-d spelling by the key it sets (R_over_d -> /model/R).
            other = "/" + "/".join(where + [SAME.get(key, key)])
            for value, end in inside:
                doc = with_value(key_study, where, key, value)
                errors = [e.message for e in validator.iter_errors(doc)
                          if list(e.absolute_path) == where + [key]]
                if errors:
                    failures.append(f"{block}/{key} = {value}: the bound itself refused: {errors}")
                # ... and sweep takes it, unless the key's range is relative to another's: a
                # schema bound looser than the engine's fails here.
                if end == "lower" and (block, key) in RELATIVE:
                    continue
                code, err = sweep_on(tmp, doc)
                if code != 0 and (pointer in err or other in err):
                    failures.append(f"{block}/{key} = {value}: inside the schema's bound, "
                                    f"refused by sweep: {err.strip()[:200]}")
            for value in values:
                checked += 1
                doc = with_value(key_study, where, key, value)
                if validator.is_valid(doc):
                    failures.append(f"{block}/{key} = {value}: the schema accepts it")
                code, err = sweep_on(tmp, doc)
                if code != 2 or (pointer not in err and other not in err):
                    failures.append(f"{block}/{key} = {value}: sweep exit {code}, "
                                    f"not refused at {pointer}: {err.strip()[:200]}")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print(f"ok: {checked} values just outside their bounds refused by the schema and by sweep")
