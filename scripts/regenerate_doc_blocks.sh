#!/usr/bin/env bash
# Rewrites the documentation blocks that show a real run's output, from a real run: the
# README's `critical_points` example (between its "generated" markers) and the results
# README's `sweep plot quick-grid --runs` ids, and the brackets quoted in quick-hysteresis'
# description. Run it after any change to the engine's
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
# The brackets quick-hysteresis' description quotes ("... lies in A..B (R/d 6) and C..D
# (R/d 9) and the backward one lower (E..F and G..H)"), from the critical_points view.
brackets=$("$sweep" query --db "$db" --csv \
  "SELECT R_over_d, forward_Cv_below, forward_Cv_above, backward_Cv_below, backward_Cv_above FROM critical_points WHERE study = 'quick-hysteresis' ORDER BY R_over_d" | tail -n +2)
python3 - studies/quick-hysteresis.json "$brackets" <<'PY'
import json, re, sys
path, rows = sys.argv[1], [r.split(",") for r in sys.argv[2].split()]
if len(rows) != 2:
    sys.exit(f"{path}: expected critical points at two sizes, got {rows}")
g = lambda x: format(float(x), "g")
(r1, f1, f2, b1, b2), (r2, f3, f4, b3, b4) = rows
study = json.load(open(path))
sentence = (f"the forward jump lies in {g(f1)}..{g(f2)} (R/d {g(r1)}) and {g(f3)}..{g(f4)} "
            f"(R/d {g(r2)}) and the backward one lower ({g(b1)}..{g(b2)} and {g(b3)}..{g(b4)})")
text, n = re.subn(r"the forward jump lies in .*? and the backward one lower \([^)]*\)", sentence,
                  study["description"])
if n != 1:
    sys.exit(f"{path}: the description has no sentence 'the forward jump lies in ...'")
study["description"] = text
open(path, "w").write(json.dumps(study, indent=2) + "\n")
PY

echo "critical_points:"; echo "$critical"; echo "quick-grid runs: $ids"; echo "brackets: $brackets"
