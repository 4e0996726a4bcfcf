"""The bounds of studies/schema/*.json that JSON Schema cannot say: a key's range relative to
another key's value (h >= d, dt <= t_contact/10, measurement_time >= sample_interval). The
schema states each as an annotation on the key, "x-sweep-relative-bound": {"minimum": "d"}
(JSON Schema's keywords, an expression in Python syntax over the keys of the same block; a
run's or a scenario's may name the model's as model.d, a steady-state rule's the run's as
run.sample_interval). This module resolves a run config or a study's base (keys left out take
the schema's defaults, a slurry's model its own, h follows d) and evaluates them.

    relative_bounds.py SCHEMA FILE...   prints each relative bound a file breaks; exit 1 if any
As a module: errors(schema, document) -> [(JSON pointer, message)]; bound_of(schema, document,
where, key, keyword) -> the bound's value for that document."""
import json
import math
import sys

NAMES = {"pi": math.pi, "floor": math.floor, "sqrt": math.sqrt, "max": max, "__builtins__": {}}
# Keys whose value is not used when another is given: block -> {key: the other}.
IGNORED = {"model": {"density": "N", "R": "R_over_d", "h": "h_over_d"},
           "drum": {"fill": "N", "packing": "N"}}


def _blocks(schema):
    """(where in a document, the block's properties) of the blocks a run config holds."""
    defs = schema["$defs"]
    steady = defs["crowd_run"]["properties"]["steady_state"]["anyOf"][1]["properties"]
    drum, dam = (k["properties"] for k in defs["scenario"]["oneOf"])
    return defs, steady, drum, dam


def _resolved(props, given, defaults=None):
    """The block's numbers: given, else the default (a slurry's own where it has one)."""
    values = {}
    for key, s in props.items():
        if key in given and isinstance(given[key], (int, float)) and not isinstance(given[key], bool):
            values[key] = given[key]
        elif defaults and key in defaults:
            values[key] = defaults[key]
        elif "default" in s and isinstance(s["default"], (int, float)):
            values[key] = s["default"]
    return values


class _Ns(dict):
    """Names an expression may use: the block's own keys, and other blocks as attributes."""

    def __getattr__(self, name):
        return self[name]


def namespaces(schema, document):
    """Per block of `document` (a run config or a study), the names its expressions see."""
    defs, steady_props, drum_props, dam_props = _blocks(schema)
    slurry = "scenario" in document
    model_given = document.get("model", {})
    model_props = defs["model"]["properties"]
    slurry_defaults = defs["model"]["x-sweep-slurry-defaults"] if slurry else None
    if slurry:  # a slurry's model keys: those with a slurry default, and h
        model_props = {k: v for k, v in model_props.items()
                       if k in slurry_defaults or k in ("h", "h_over_d")}
    model = _resolved(model_props, model_given, slurry_defaults)
    d = model.get("d")
    for key, per_d in (("h", "h_over_d"), ("R", "R_over_d")):
        if key in model_given or key not in model_props:
            continue
        if per_d in model_given:
            model[key] = model_given[per_d] * d
        elif "x-sweep-default-per-d" in model_props[key]:
            model[key] = model_props[key]["x-sweep-default-per-d"] * d
    model["t_contact"] = math.pi * math.sqrt(model["m"] / (2 * model["kn"]))
    run_given = document.get("run", {})
    if slurry:
        run = _resolved(defs["slurry_run"]["properties"], run_given)
        run["t_contact"] = model["t_contact"]
        run["time_step"] = run.get("dt") or model["t_contact"] / run["dt_per_contact"]
        scenario = document["scenario"]
        props = drum_props if scenario.get("kind") == "drum" else dam_props
        block = "drum" if props is drum_props else "incline_dam"
        out = {"model": _Ns(model), "slurry_run": _Ns(run, model=_Ns(model)),
               block: _Ns(_resolved(props, scenario), model=_Ns(model))}
        return out
    run = _resolved(defs["crowd_run"]["properties"], run_given)
    rule = run_given.get("steady_state", {})
    steady = _resolved(steady_props, rule if isinstance(rule, dict) else {})
    return {"model": _Ns(model), "run": _Ns(run, model=_Ns(model)),
            "steady_state": _Ns(steady, run=_Ns(run), model=_Ns(model))}


def block_properties(schema):
    """block name -> (where in a document, its properties)."""
    defs, steady, drum, dam = _blocks(schema)
    return {"model": (["model"], defs["model"]["properties"]),
            "run": (["run"], defs["crowd_run"]["properties"]),
            "steady_state": (["run", "steady_state"], steady),
            "slurry_run": (["run"], defs["slurry_run"]["properties"]),
            "drum": (["scenario"], drum), "incline_dam": (["scenario"], dam)}


def _evaluate(expression, names):
    return eval(expression, dict(NAMES), names)  # the schema's own expressions


def bound_of(schema, document, block, key, keyword):
    """The value of `key`'s relative bound `keyword` in `document`."""
    props = block_properties(schema)[block][1]
    expression = props[key]["x-sweep-relative-bound"][keyword]
    return _evaluate(expression, namespaces(schema, document)[block])


def _breaks(keyword, value, bound):
    return {"minimum": value < bound, "exclusiveMinimum": value <= bound,
            "maximum": value > bound, "exclusiveMaximum": value >= bound}[keyword]


def errors(schema, document):
    """[(JSON pointer, message)] for each relative bound a key of `document` breaks (given,
    or at its default)."""
    found = []
    spaces = namespaces(schema, document)
    for block, (where, props) in block_properties(schema).items():
        if block not in spaces:
            continue
        given = document
        for part in where:
            given = given.get(part, {}) if isinstance(given, dict) else {}
        if not isinstance(given, dict):
            continue
        for key, s in props.items():
            # A key given, or left at its default, that the run uses (a default density or
            # fill beside a given N is not used).
            value = given.get(key, spaces[block].get(key))
            if key in IGNORED.get(block, {}) and IGNORED[block][key] in given:
                continue
            if not isinstance(value, (int, float)) or isinstance(value, bool):
                continue
            for keyword, expression in s.get("x-sweep-relative-bound", {}).items():
                try:
                    bound = _evaluate(expression, spaces[block])
                except (KeyError, ZeroDivisionError, TypeError) as error:
                    found.append(("/" + "/".join(where + [key]),
                                  f"{keyword} {expression}: cannot evaluate ({error!r})"))
                    continue
                if _breaks(keyword, value, bound):
                    found.append(("/" + "/".join(where + [key]),
                                  f"{value} breaks {keyword} {expression} = {bound:.17g}"))
    return found


if __name__ == "__main__":
    schema = json.load(open(sys.argv[1]))
    bad = 0
    for path in sys.argv[2:]:
        for pointer, message in errors(schema, json.load(open(path))):
            print(f"{path}: {pointer}: {message}")
            bad += 1
    sys.exit(1 if bad else 0)
