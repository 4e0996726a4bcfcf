#!/usr/bin/env bash
# Rewrites the documentation blocks that show a real run's output, from a real run: the
# README's `critical_points` example (between its "generated" markers) and the results
# README's `sweep plot quick-grid --runs` ids. Run it after any change to the engine's
# numbers (a new engine version, new random draws), then commit what it changed.
#   scripts/regenerate_doc_blocks.sh [BUILD_DIR]      (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
sweep=${1:-build}/sweep
db=$(mktemp -d)/docs.db
trap 'rm -rf "$(dirname "$db")"' EXIT
"$sweep" run studies/quick-hysteresis.json --db "$db" >/dev/null
"$sweep" run studies/quick-grid.json --db "$db" >/dev/null

critical=$("$sweep" query --db "$db" \
  "SELECT R_over_d, Cv_crit_forward, Cv_crit_backward, Cv_crit_mean FROM critical_points WHERE study = 'quick-hysteresis'")
python3 - README.md "$critical" <<'PY'
import re, sys
path, block = sys.argv[1], sys.argv[2]
text = open(path).read()
begin, end = "<!-- generated: critical_points -->", "<!-- end generated -->"
pattern = re.compile(re.escape(begin) + r".*?" + re.escape(end), re.S)
if not pattern.search(text):
    sys.exit(f"{path}: no {begin} ... {end} block")
text = pattern.sub(lambda _: f"{begin}\n```\n{block}\n```\n{end}", text, count=1)
open(path, "w").write(text)
PY

# Two done runs of quick-grid: the lowest and the highest Cv at the middle beta.
ids=$("$sweep" query --db "$db" --csv \
  "SELECT substr(r.run_id, 1, 8) FROM runs r JOIN study_runs s USING (run_id) WHERE s.study = 'quick-grid' AND r.status = 'done' AND r.beta = 0.01 ORDER BY r.Cv" \
  | tail -n +2 | sed -n '1p;$p' | tr '\n' ' ' | sed 's/ $//')
sed -i "s|^sweep plot quick-grid --runs [0-9a-f ]*  *#|sweep plot quick-grid --runs $ids   #|" results/README.md
echo "critical_points:"; echo "$critical"; echo "quick-grid runs: $ids"
