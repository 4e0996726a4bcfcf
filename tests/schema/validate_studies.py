"""Validates study files against the committed JSON Schema with python3-jsonschema (an
independent validator), and checks that the schema refuses what the parser refuses:
    validate_studies.py STUDY_SCHEMA RUN_CONFIG_SCHEMA STUDY.json...
Each study's blocks are also validated as a run config ({"model", "run", "scenario"}), and
against the schema's relative bounds (x-sweep-relative-bound, relative_bounds.py)."""
import copy
import json
import os
import sys

import jsonschema

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import relative_bounds  # noqa: E402

study_schema = json.load(open(sys.argv[1]))
run_schema = json.load(open(sys.argv[2]))
for schema in (study_schema, run_schema):
    jsonschema.validators.validator_for(schema).check_schema(schema)
study_validator = jsonschema.validators.validator_for(study_schema)(study_schema)
run_validator = jsonschema.validators.validator_for(run_schema)(run_schema)

failures = []
studies = []
for path in sys.argv[3:]:
    study = json.load(open(path))
    studies.append(study)
    for error in study_validator.iter_errors(study):
        failures.append(f"{path}: {'/'.join(map(str, error.absolute_path))}: {error.message}")
    config = {k: study[k] for k in ("model", "run", "scenario") if k in study}
    for error in run_validator.iter_errors(config):
        failures.append(f"{path} as a run config: "
                        f"{'/'.join(map(str, error.absolute_path))}: {error.message}")
    for pointer, message in relative_bounds.errors(run_schema, config):
        failures.append(f"{path}: {pointer}: {message}")

# What the parser refuses, the schema refuses too (else it would accept anything).
base = next(s for s in studies if s.get("kind") == "hysteresis")
refused = {
    "an unknown top-level key": lambda s: s.update({"Cvv": [1]}),
    "an unknown model key": lambda s: s.setdefault("model", {}).update({"Cvv": 1}),
    "an unknown run key": lambda s: s.setdefault("run", {}).update({"sample_intervl": 1}),
    "a string for a number": lambda s: s.setdefault("model", {}).update({"Cv": "high"}),
    "a fraction for a whole number": lambda s: s.setdefault("run", {}).update({"msd_frames": 2.5}),
    "an unknown kind": lambda s: s.update({"kind": "hysterisis"}),
    "a grid key in a hysteresis study": lambda s: s.update({"axes": {"Cv": [1]}}),
    "no name": lambda s: s.pop("name"),
}
for what, change in refused.items():
    bad = copy.deepcopy(base)
    change(bad)
    if study_validator.is_valid(bad):
        failures.append(f"the schema accepts {what}")
# ... and a relative bound broken (h below d), which only the annotation says.
bad = copy.deepcopy(base)
bad.setdefault("model", {}).pop("h_over_d", None)
bad["model"].update({"d": 0.5, "h": 0.4})
if not any(p == "/model/h" for p, _ in relative_bounds.errors(study_schema, bad)):
    failures.append("the relative bounds accept h = 0.4 below d = 0.5")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print(f"ok: {len(studies)} study files valid, {len(refused)} bad ones refused")
