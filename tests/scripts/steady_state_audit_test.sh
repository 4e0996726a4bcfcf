#!/usr/bin/env bash
# scripts/steady_state_audit.py re-applies the engine's steady-state rule to the stored
# samples: on a study it has just run, its first passing sample must be the one where every
# run declared steady (--check), and no steps are spent after the rule could pass.
# Usage: steady_state_audit_test.sh SWEEP PYTHON AUDIT_SCRIPT
set -eu
sweep=$1 python=$2 audit=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat >"$dir/steady.json" <<'JSON'
{"name": "steady-audit", "kind": "hysteresis", "model": {"density": 3},
 "run": {"steady_state": {"min_time": 3, "window": 1.5, "max_time": 30}, "sample_interval": 0.25,
         "measurement_time": 1},
 "R_over_d": [4, 5], "Cv": [0.5, 1, 2, 4, 8]}
JSON
"$sweep" run "$dir/steady.json" --db "$dir/s.db" --jobs 2 >"$dir/run.log" 2>&1 ||
  { cat "$dir/run.log"; exit 1; }
"$python" "$audit" "$dir/s.db" --study steady-audit --check | tee "$dir/audit.txt"
grep -q "every run's first pass of the script's rule is the sample where it declared steady" \
  "$dir/audit.txt"
# Some runs must have waited past their first chance, or the check proves little.
awk 'NR > 1 && $1 ~ /^[0-9.]+$/ { runs += $2; first += $4 } END { exit !(runs > first) }' \
  "$dir/audit.txt" || { echo "every run was steady at its first chance: a weak check"; exit 1; }
