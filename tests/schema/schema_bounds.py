"""For every numeric key of the parameter tables (the committed JSON Schema's model, run,
steady-state, slurry-run and scenario keys), a value just outside its bound: the schema
(python3-jsonschema, with the relative bounds of relative_bounds.py) refuses it, and so does
`sweep` (exit 2, naming the key's path), so that no schema-valid value lies outside the
engine's range there. The bound itself (an inclusive one, or just inside an exclusive one)
is valid in the schema and taken by `sweep`, so no schema bound is looser than the engine's.
The same for every relative bound ("x-sweep-relative-bound": h >= d, fill that gives a
grain, ...), evaluated on the test's study: just outside, at and just inside it, the schema
with its relative bounds and `sweep` agree, and wherever they disagree the test says so.
Every key has a description that ends its words (no "in (0, ") and every numeric key a
bound. `sweep run --dry-run --dot` checks a study without measuring anything.
    schema_bounds.py SWEEP STUDY_SCHEMA"""
import copy
import json
import math
import os
import re
import subprocess
import sys
import tempfile

import jsonschema

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import relative_bounds  # noqa: E402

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
SCHEMA_BLOCK = {"slurry run": "slurry_run"}  # this test's block names -> the schema's
# Keys of the model block that only slurry runs take (the grain contact law): tried on a drum.
SLURRY_MODEL = {"restitution", "friction", "wall_friction", "kt_over_kn"}
INCLINE_RUN = {"equilibration_time", "measurement_time", "sample_interval", "surface_bins"}
# What sweep refuses beyond the schema, by design (docs/studies.md, "Relative bounds"): a
# placement that does not fit (tried at validation) and the 1e8-particle memory limit. Listed
# in the output, not failures.
BEYOND_THE_SCHEMA = ("cannot be placed", "GB of memory")
beyond = []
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


def schema_verdict(doc, where, key):
    """(what the schema with its relative bounds says of the whole study, what it says of the
    key at `where`)."""
    pointer = "/" + "/".join(where + [key])
    absolute = [e.message for e in validator.iter_errors(doc)]
    relative = relative_bounds.errors(schema, doc)
    return absolute + [f"{p}: {m}" for p, m in relative], [m for p, m in relative if p == pointer]


def whole_values(keyword, bound):
    """(just outside, at or just inside) for an integer key."""
    if keyword in ("minimum", "exclusiveMinimum"):
        first = math.floor(bound) + 1 if keyword == "exclusiveMinimum" or bound != math.floor(bound) \
            else int(bound)
        return [first - 1], [first]
    last = math.ceil(bound) - 1 if keyword == "exclusiveMaximum" or bound != math.ceil(bound) \
        else int(bound)
    return [last + 1], [last]


def with_value(study, where, key, value):
    doc = copy.deepcopy(study)
    target = doc
    for part in where:
        target = target.setdefault(part, {})
    target[key] = value
    if where == ["scenario"] and key == "Fr":
        doc["scenario"].pop("rpm", None)  # rpm or Fr, not both
    if where == ["model"]:  # one spelling of R and of h
        for a, b in SAME.items():
            if key in (a, b):
                doc["model"].pop(b if key == a else a, None)
    if where == ["scenario"] and key == "N":
        doc["scenario"].pop("fill", None)  # N or fill (and packing), not both
        doc["scenario"].pop("packing", None)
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
            pointer = "/" + "/".join(where + [key]) + ":"
            # sweep names a per-d spelling by the key it sets (R_over_d -> /model/R).
            other = "/" + "/".join(where + [SAME.get(key, key)]) + ":"

            def agree(value, what):
                """The schema (with its relative bounds) and sweep take or refuse it alike."""
                doc = with_value(key_study, where, key, value)
                said, _ = schema_verdict(doc, where, key)
                code, err = sweep_on(tmp, doc)
                if not said and code == 2 and any(w in err for w in BEYOND_THE_SCHEMA):
                    beyond.append(f"{block}/{key} = {value!r}: {err.strip()[-160:]}")
                elif bool(said) != (code == 2):
                    failures.append(f"{block}/{key} = {value!r} ({what}): schema "
                                    f"{said[:2] or 'takes it'}, sweep exit {code}: "
                                    f"{err.strip()[:200]}")
                return doc, said, code, err

            for value, end in inside:
                doc = with_value(key_study, where, key, value)
                errors = [e.message for e in validator.iter_errors(doc)
                          if list(e.absolute_path) == where + [key]]
                if errors:
                    failures.append(f"{block}/{key} = {value}: the bound itself refused: {errors}")
                # ... and sweep takes it exactly when the schema's relative bounds do: a
                # schema bound looser than the engine's fails here.
                agree(value, f"inside the {end} absolute bound")
            for value in values:
                checked += 1
                doc = with_value(key_study, where, key, value)
                if validator.is_valid(doc):
                    failures.append(f"{block}/{key} = {value}: the schema accepts it")
                code, err = sweep_on(tmp, doc)
                if code != 2 or (pointer not in err and other not in err):
                    failures.append(f"{block}/{key} = {value}: sweep exit {code}, "
                                    f"not refused at {pointer}: {err.strip()[:200]}")
            # Each relative bound, evaluated on this study: just outside it both refuse, naming
            # the key; at and just inside it both take it (or both refuse, where an absolute
            # bound is tighter). A count rounded at x = 0.5 (agents from a density, grains from
            # a fill) is not tried at its bound itself: two orders of the same arithmetic may
            # round it either way.
            for keyword, expression in s.get("x-sweep-relative-bound", {}).items():
                bound = relative_bounds.bound_of(schema, key_study, SCHEMA_BLOCK.get(block, block),
                                                 key, keyword)
                low = keyword in ("minimum", "exclusiveMinimum")
                if s.get("type") == "integer":
                    out, ins = whole_values(keyword, bound)
                else:
                    step = max(1e-300, 1e-6 * abs(bound))
                    out = [bound - step if low else bound + step]
                    ins = [bound + step if low else bound - step]
                    if keyword.startswith("exclusive"):
                        out.append(bound)
                    elif "0.5" not in expression:
                        ins.append(bound)
                for value in out:
                    checked += 1
                    doc, said, code, err = agree(value, f"outside {keyword} {bound!r}")
                    if not schema_verdict(doc, where, key)[1]:
                        failures.append(f"{block}/{key} = {value!r}: outside {keyword} "
                                        f"{expression} = {bound!r}, the relative bound takes it")
                    if code != 2 or (pointer not in err and other not in err):
                        failures.append(f"{block}/{key} = {value!r}: outside {keyword} {bound!r}, "
                                        f"sweep exit {code}, not refused at {pointer} "
                                        f"{err.strip()[:200]}")
                for value in ins:
                    checked += 1
                    agree(value, f"inside {keyword} {bound!r}")

if beyond:
    print("refused by sweep beyond the schema (placements, the particle limit):")
    print("\n".join("  " + b for b in beyond))
if failures:
    print("\n".join(failures))
    sys.exit(1)
print(f"ok: {checked} values at and just outside their bounds (absolute and relative): the "
      f"schema and sweep agree")
