#!/usr/bin/env bash
# Rewrites what is generated from the parameter tables: the JSON Schemas under
# studies/schema/ and the key tables of studies/README.md (between its "generated: key
# tables" markers). Run it after a change to a table or to parameter_schema.cpp, then commit
# what it changed (tests/orchestrator/json_schema_test.cpp fails until then).
#   scripts/update_key_tables.sh [BUILD_DIR]      (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
sweep=${1:-build}/sweep
"$sweep" schema study > studies/schema/study.schema.json
"$sweep" schema run-config > studies/schema/run-config.schema.json
python3 - studies/README.md "$("$sweep" schema markdown)" <<'PY'
import re, sys
path, block = sys.argv[1], sys.argv[2]
text = open(path).read()
begin, end = "<!-- generated: key tables -->", "<!-- end generated: key tables -->"
pattern = re.compile(re.escape(begin) + r".*?" + re.escape(end), re.S)
if not pattern.search(text):
    sys.exit(f"{path}: no {begin} ... {end} block")
text = pattern.sub(lambda _: f"{begin}\n{block}\n{end}", text, count=1)
open(path, "w").write(text)
PY
