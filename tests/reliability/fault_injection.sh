#!/usr/bin/env bash
# Fault injection for `sweep`: hostile inputs, database paths, read-only query,
# damaged files, signals and a full disk, through the built binary. Each case prints
# "ok" or "FAIL"; the script exits 1 if any failed. Parts that need to mount a file system
# (read-only storage) skip with a message where mounting is not possible.
#   usage: fault_injection.sh path/to/sweep
set -u
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
SWEEP=$(realpath "$1")
WORK=$(mktemp -d)
trap 'umount "$WORK/ro" 2>/dev/null; rm -rf "$WORK"' EXIT
cd "$WORK"
source "$HERE/fault_cases.sh"

cat >tiny.json <<'JSON'
{"name": "tiny", "kind": "hysteresis", "model": {"R_over_d": 4, "crowd_interval": 1},
 "run": {"steady_state": false, "equilibration_time": 0.5, "measurement_time": 0.5},
 "R_over_d": [4], "Cv": [0.5, 2], "directions": ["forward"]}
JSON
# Long enough to be caught in flight (about 10 s on one core), checkpoints every 0.2 s.
cat >slow.json <<'JSON'
{"name": "slow", "kind": "hysteresis", "model": {"R_over_d": 6, "crowd_interval": 1},
 "run": {"steady_state": false, "equilibration_time": 4, "measurement_time": 4},
 "R_over_d": [6], "Cv": [0.5, 1, 2, 4], "directions": ["forward"]}
JSON

# Waits (up to 60 s) until `sweep status` says a writer is active on database $1.
wait_for_writer() {
  for _ in $(seq 600); do
    "$SWEEP" status --db "$1" 2>/dev/null | grep -q "is writing to it now" && return 0
    sleep 0.1
  done
  return 1
}
# Waits (up to 60 s) until SQL $2 on database $1 prints a number >= $3.
wait_for_count() {
  for _ in $(seq 600); do
    local n
    n=$("$SWEEP" query --csv --db "$1" "$2" 2>/dev/null | tail -1)
    [ -n "$n" ] && [ "$n" -ge "$3" ] 2>/dev/null && return 0
    sleep 0.1
  done
  return 1
}

echo "== database paths"
mkdir -p empty && cd empty
run_case "run --db '' is refused" 2 "--db is empty" "$SWEEP" run ../tiny.json --db ""
run_case "run --db :memory: is refused" 2 "in-memory name or URI" "$SWEEP" run ../tiny.json --db :memory:
run_case "run --db file:x.db is refused" 2 "URI" "$SWEEP" run ../tiny.json --db "file:x.db"
run_case "run --db file:...mode=memory is refused" 2 "URI" "$SWEEP" run ../tiny.json --db "file:x.db?mode=memory"
run_case "status --db '' is refused" 2 "--db is empty" "$SWEEP" status --db ""
run_case "query --db '' is refused" 2 "--db is empty" "$SWEEP" query --db "" "SELECT 1"
run_case "plot --db '' is refused" 2 "--db is empty" "$SWEEP" plot --all --db ""
mkdir folder
run_case "run --db FOLDER is refused" 2 "names a folder" "$SWEEP" run ../tiny.json --db folder
rmdir folder
if [ -z "$(ls -A .)" ]; then pass "refused --db values created nothing"; else fail "refused --db values created: $(ls -A .)"; fi
cd ..

run_case "a first session fills db.sqlite" 0 "" "$SWEEP" run tiny.json --db db.sqlite
cp db.sqlite tiny.sqlite  # a finished database (one file, rollback journal) for the cases below
run_case "a finished database is left in rollback-journal mode" 0 "^delete$" "$SWEEP" query --csv --db tiny.sqlite "PRAGMA journal_mode"
ln -s db.sqlite link.sqlite
mkdir -p sub && ln -s ../db.sqlite sub/other.sqlite
"$SWEEP" run slow.json --db db.sqlite --jobs 1 --checkpoint-interval 0.2 >slow.txt 2>&1 &
writer=$!
if wait_for_writer db.sqlite; then
  run_case "a symlink to the database meets the writer lock" 2 "another .sweep run. is writing" \
    "$SWEEP" run slow.json --db link.sqlite
  run_case "a ./ path to the database meets the writer lock" 2 "another .sweep run. is writing" \
    "$SWEEP" run slow.json --db ./db.sqlite
  run_case "a symlink in another folder meets the writer lock" 2 "another .sweep run. is writing" \
    "$SWEEP" run slow.json --db sub/other.sqlite
  run_case "status through a symlink sees the writer" 0 "is writing to it now" \
    "$SWEEP" status --db link.sqlite
  echo "== SIGHUP"
  wait_for_count db.sqlite "SELECT COUNT(*) FROM checkpoints" 1 || true
  kill -HUP $writer
  wait $writer
  code=$?
  if [ $code -eq 130 ] && grep -q "checkpointed" slow.txt; then pass "SIGHUP stops like SIGTERM (exit 130, checkpointed)"; else fail "SIGHUP: exit $code: $(cat slow.txt)"; fi
  run_case "after SIGHUP no run is left running" 0 "^0$" "$SWEEP" query --csv --db db.sqlite "SELECT COUNT(*) FROM runs WHERE status = 'running'"
else
  fail "the slow study never showed up as a writer: $(cat slow.txt)"
  kill $writer 2>/dev/null
  wait $writer
fi

echo "== nothing reaches std::terminate"
printf '{"name": "big", "kind": "hysteresis", "model": {"R_over_d": 4, "beta": 1e400}, "R_over_d": [4], "Cv": [1]}' >big.json
run_case "1e400 in a study names the file and the field" 2 "big.json: /model/beta: number overflow" "$SWEEP" run big.json --db big.db
printf '{"model": {"Cv": -1e400}}' >bigrun.json
run_case "1e400 in a run config names the field" 2 "bigrun.json: /model/Cv" "$SWEEP" simulate bigrun.json --out simout
printf '{"name": "big", "kind": "hysteresis", "R_over_d": [4], "Cv": [1, 2, 1e999]}' >biglist.json
run_case "1e999 in a list names its index" 2 "biglist.json: /Cv/2" "$SWEEP" run biglist.json --db big.db
{ head -c 200000 /dev/zero | tr '\0' '['; head -c 200000 /dev/zero | tr '\0' ']'; } >deep.json
run_case "JSON nested 200000 deep is refused before recursion" 2 "nested deeper than 64" "$SWEEP" run deep.json --db big.db
mkdir adir
run_case "a folder as the study file" 2 "is a folder" "$SWEEP" run adir --db big.db
run_case "a device as the study file" 2 "special file" "$SWEEP" run /dev/zero --db big.db
run_case "a device as the run config" 2 "special file" "$SWEEP" simulate /dev/zero --out simout
printf '{"model": {"R_over_d": 4}}' >plain.json
run_case "a folder as the state file" 2 "is a folder" "$SWEEP" simulate plain.json --initial adir --out simout
for jobs in 0 -1 100000000 99999999999999999999 abc 1.5; do
  run_case "--jobs $jobs" 2 "must be (a whole number )?>= 1 and <= 1024" "$SWEEP" run tiny.json --db big.db --jobs "$jobs"
done
run_case "--threads 1000000 (simulate)" 2 ">= 1 and <= 1024" "$SWEEP" simulate tiny.json --threads 1000000
run_case "--checkpoint-interval 0" 2 "seconds > 0" "$SWEEP" run tiny.json --db big.db --checkpoint-interval 0
if [ ! -e big.db ] && [ ! -e simout ]; then pass "refused inputs created no database and no output"; else fail "refused inputs created files: $(ls -d big.db* simout 2>/dev/null)"; fi

echo "== cost caps and allocation sizes"
cat >hugegrid.json <<'JSON'
{"name": "huge", "kind": "grid", "model": {"R_over_d": 4},
 "axes": {"Cv": {"from": 1, "to": 2, "count": 100000}, "beta": {"from": 0.01, "to": 0.02, "count": 100000},
          "eta": {"from": 0.1, "to": 1, "count": 100000}}}
JSON
start=$(date +%s%N)
run_case "a 1e15-run grid is refused with its count" 2 "1e\+15 runs" "$SWEEP" run hugegrid.json --dry-run
elapsed=$((($(date +%s%N) - start) / 1000000))
if [ $elapsed -lt 3000 ]; then pass "  ... in $elapsed ms"; else fail "the 1e15-run grid took $elapsed ms to refuse"; fi
cat >hugehyst.json <<'JSON'
{"name": "hh", "kind": "hysteresis", "model": {"R_over_d": 4},
 "R_over_d": {"from": 4, "to": 5, "count": 1000}, "Cv": {"from": 1, "to": 2, "count": 1000}}
JSON
run_case "a 2e6-run hysteresis study is refused with its count" 2 "2e\+06 runs" "$SWEEP" run hugehyst.json --dry-run
cat >costly.json <<'JSON'
{"name": "costly", "kind": "grid", "model": {"R_over_d": 1000},
 "run": {"steady_state": {"min_time": 100, "window": 50, "max_time": 1e7}, "measurement_time": 100},
 "axes": {"Cv": [1, 2]}}
JSON
run_case "a study of few but absurdly long runs is refused with its agent-steps" 2 "1.22e\+17 agent-steps" "$SWEEP" run costly.json --dry-run --db costly.sqlite
[ ! -e costly.sqlite ] && pass "  ... and no database created" || fail "the refused costly study created its database"
printf '{"model": {"R_over_d": 1e6}}' >hugearena.json
start=$(date +%s%N)
run_case "an arena of 3e12 agents is refused with the memory" 2 "GB of memory" "$SWEEP" simulate hugearena.json --out simout
elapsed=$((($(date +%s%N) - start) / 1000000))
if [ $elapsed -lt 1000 ]; then pass "  ... in $elapsed ms"; else fail "the 3e12-agent arena took $elapsed ms to refuse"; fi
printf '{"model": {"R_over_d": 1e7, "N": 10}}' >sparse.json
run_case "a sparse arena (N 10, R/d 1e7: 1.3e8 wall particles) is refused" 2 "GB of memory" "$SWEEP" simulate sparse.json --out simout
printf '{"model": {"N": 2147483647, "R_over_d": 1e5}}' >bigN.json
run_case "N = 2^31-1 is refused with the memory" 2 "GB of memory" "$SWEEP" simulate bigN.json --out simout
printf '{"model": {"seed": 1e30}}' >seed.json
run_case "a seed past 2^63 is refused" 2 "seed" "$SWEEP" simulate seed.json --out simout
printf '{"model": {"R_over_d": 4}, "run": {"profile_bins": 1e12}}' >bins.json
run_case "profile_bins 1e12 is refused" 2 "profile_bins" "$SWEEP" simulate bins.json --out simout
printf '{"model": {"Cv": 0.02}, "scenario": {"kind": "drum", "D": 1e6, "rpm": 2}}' >drum.json
run_case "a drum of 1e6 m is refused with the memory" 2 "GB of memory" "$SWEEP" simulate drum.json --out simout

echo "== state files"
printf '{"model": {"R_over_d": 4}, "run": {"steady_state": false, "equilibration_time": 0.1, "measurement_time": 0.1, "sample_interval": 0.05}}' >short.json
printf 'kind,x,y,vx,vy\nagent,0,0,0,0\nagent,0.5,0,0,0\n' >nowalls.csv
run_case "a state without wall rows (a segfault before)" 2 "0 wall rows" "$SWEEP" simulate short.json --initial nowalls.csv --out simout
run_case "sweep forces refuses a state without wall rows too" 2 "0 wall rows" "$SWEEP" forces short.json --state nowalls.csv
# A ring of 60 walls on radius 2.25 m; agents given as "x y" pairs.
walls() { awk 'BEGIN { for (k = 0; k < 60; k++) printf "wall,%.17g,%.17g,0,0\n", 2.25 * cos(2 * 3.141592653589793 * k / 60), 2.25 * sin(2 * 3.141592653589793 * k / 60) }'; }
state() {
  local name=$1
  shift
  { echo "kind,x,y,vx,vy"; for p in "$@"; do echo "agent,${p% *},${p#* },0,0"; done; walls; } >"$name"
}
state good.csv "0 0" "1 0" "0 1"
state twins.csv "0 0" "1 0" "1 0"
state outside.csv "0 0" "1 0" "9 0"
{ echo "kind,x,y,vx,vy"; echo "agent,0,0,0,0"; walls | head -59; echo "wall,1e6,0,0,0"; } >farwall.csv
run_case "two agents at one position name both rows" 2 "twins.csv:3 and .*twins.csv:4: two particles at the same position" "$SWEEP" simulate short.json --initial twins.csv --out simout
run_case "an agent outside the ring names its row" 2 "outside.csv:4: agent at distance 9" "$SWEEP" simulate short.json --initial outside.csv --out simout
run_case "a wall row far from the ring names its row" 2 "farwall.csv:62: wall at distance" "$SWEEP" simulate short.json --initial farwall.csv --out simout
touch afile
run_case "--out that is a file is refused before the run" 2 "--out afile: exists and is not a folder" "$SWEEP" simulate short.json --initial good.csv --out afile
run_case "a good state file runs" 0 "wrote" "$SWEEP" simulate short.json --initial good.csv --out simgood

echo "== sweep query reads only"
before=$(sha256sum tiny.sqlite | cut -d' ' -f1)
for sql in "VACUUM INTO '$WORK/copy.db'" "ATTACH '$WORK/att.db' AS x" "CREATE TABLE t (x)" \
  "INSERT INTO studies (name) VALUES ('x')" "DELETE FROM runs" "UPDATE runs SET status = 'done'" \
  "DROP VIEW hysteresis" "PRAGMA journal_mode = WAL" "PRAGMA user_version = 7" "PRAGMA writable_schema = ON" \
  "VACUUM" "REINDEX" "ANALYZE" "BEGIN IMMEDIATE" "SELECT load_extension('x')"; do
  code=0
  "$SWEEP" query --db tiny.sqlite "$sql" >q.txt 2>&1 || code=$?
  if [ $code -eq 2 ]; then pass "query refuses: $sql"; else fail "query '$sql': exit $code: $(cat q.txt)"; fi
done
if [ ! -e copy.db ] && [ ! -e att.db ]; then pass "no file created by VACUUM INTO / ATTACH"; else fail "a query created a file"; fi
if [ "$(sha256sum tiny.sqlite | cut -d' ' -f1)" = "$before" ]; then pass "the database is unchanged by refused queries"; else fail "a refused query changed the database"; fi
run_case "reads still work" 0 "^2$" "$SWEEP" query --csv --db tiny.sqlite "SELECT COUNT(*) FROM runs"
run_case "reporting pragmas work" 0 "delete" "$SWEEP" query --db tiny.sqlite "PRAGMA journal_mode"
run_case "table_info works" 0 "run_id" "$SWEEP" query --db tiny.sqlite "PRAGMA table_info(runs)"
start=$(date +%s%N)
run_case "--timeout stops a runaway query" 2 "timeout" "$SWEEP" query --db tiny.sqlite --timeout 0.5 \
  "WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM c) SELECT COUNT(*) FROM c"
elapsed=$((($(date +%s%N) - start) / 1000000))
if [ $elapsed -lt 5000 ]; then pass "  ... in $elapsed ms"; else fail "--timeout 0.5 took $elapsed ms"; fi
# Rows stream: 3e6 rows of 200 bytes (600 MB if held) under a 400 MB address-space limit.
rows=$( (ulimit -v 400000; "$SWEEP" query --csv --db tiny.sqlite \
  "WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM c LIMIT 3000000) SELECT x, printf('%.200c', 'y') FROM c") | wc -l)
if [ "$rows" -eq 3000001 ]; then pass "3e6 rows streamed under a 400 MB limit"; else fail "streamed query printed $rows lines"; fi
rows=$( (ulimit -v 400000; "$SWEEP" query --db tiny.sqlite \
  "WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM c LIMIT 3000000) SELECT x, printf('%.200c', 'y') FROM c") | wc -l)
if [ "$rows" -eq 3000003 ]; then pass "3e6 aligned rows streamed under a 400 MB limit"; else fail "aligned streamed query printed $rows lines"; fi

echo "== read-only storage"
mkdir -p ro
# The same database left in WAL mode (as a killed `sweep run` leaves it), its WAL checkpointed.
cp tiny.sqlite tiny-wal.sqlite && sqlite3 tiny-wal.sqlite "PRAGMA journal_mode=WAL" >/dev/null
# And one whose WAL still holds a commit (copied while a writer had it open).
mkdir -p walc && cp tiny.sqlite walc/tiny-walc.sqlite && python3 -c "
import shutil, sqlite3
c = sqlite3.connect('walc/tiny-walc.sqlite'); c.execute('PRAGMA journal_mode=WAL')
c.execute('CREATE TABLE scratch(a)'); c.commit()
shutil.copy('walc/tiny-walc.sqlite', 'tiny-walc.sqlite'); shutil.copy('walc/tiny-walc.sqlite-wal', 'tiny-walc.sqlite-wal')"
if mount -t tmpfs tmpfs ro 2>/dev/null && cp tiny.sqlite tiny-wal.sqlite tiny-walc.sqlite tiny-walc.sqlite-wal ro/ && mount -o remount,ro ro 2>/dev/null; then
  run_case "query on a read-only file system" 0 "^2$" "$SWEEP" query --csv --db ro/tiny.sqlite "SELECT COUNT(*) FROM results"
  run_case "status on a read-only file system" 0 "tiny" "$SWEEP" status --db ro/tiny.sqlite
  run_case "plot on a read-only file system" 0 "" "$SWEEP" plot tiny --db ro/tiny.sqlite --out plot-ro
  [ -s plot-ro/tiny/hysteresis_loops.svg ] && pass "plot on a read-only file system drew the loop" || fail "plot on a read-only file system drew no loop: $(ls -R plot-ro | head -c 300)"
  run_case "query of a WAL-mode file on a read-only file system" 0 "^2$" "$SWEEP" query --csv --db ro/tiny-wal.sqlite "SELECT COUNT(*) FROM results"
  run_case "plot of a WAL-mode file on a read-only file system" 0 "" "$SWEEP" plot tiny --db ro/tiny-wal.sqlite --out plot-ro-wal
  [ -s plot-ro-wal/tiny/hysteresis_loops.svg ] && pass "plot of a WAL-mode file on a read-only file system drew the loop" || fail "plot of a WAL-mode file on a read-only file system drew no loop"
  run_case "query of a file whose WAL holds commits, on a read-only file system: exit 2" 2 "commits still in" "$SWEEP" query --db ro/tiny-walc.sqlite "SELECT 1"
  run_case "plot of a file whose WAL holds commits, on a read-only file system: exit 2" 2 "commits still in" "$SWEEP" plot tiny --db ro/tiny-walc.sqlite --out plot-ro-walc
  run_case "sweep run on a read-only file system: exit 2" 2 "" "$SWEEP" run tiny.json --db ro/tiny.sqlite
  umount ro
else
  umount ro 2>/dev/null
  echo "skip read-only storage: cannot mount a read-only tmpfs here (needs root)"
fi

echo "== damaged files"
# flip_byte DB TABLE COLUMN WHERE OFFSET: the blob's byte at OFFSET (from 1) changed.
flip_byte() {
  local old new
  old=$(sqlite3 "$1" "SELECT hex(substr($3, $5, 1)) FROM $2 WHERE $4")
  new=5A
  [ "$old" = 5A ] && new=A5
  sqlite3 "$1" "UPDATE $2 SET $3 = CAST(substr($3, 1, $(($5 - 1))) || x'$new' || substr($3, $(($5 + 1))) AS BLOB) WHERE $4"
}
# Damage in the data (a page of the samples table, which status does not read) and in
# the schema (the first pages).
cp tiny.sqlite damaged.sqlite
page=$(sqlite3 damaged.sqlite "SELECT MAX(pageno) FROM dbstat WHERE name = 'samples'")
dd if=/dev/urandom of=damaged.sqlite bs=4096 seek=$((page - 1)) count=1 conv=notrunc 2>/dev/null
run_case "sweep run refuses a database with damaged data, pointing to .recover" 2 "damaged \(quick_check.*\.recover" "$SWEEP" run tiny.json --db damaged.sqlite
run_case "sweep status warns about a damaged database" 0 "warning: .*damaged" "$SWEEP" status --db damaged.sqlite
run_case "sweep query warns about a damaged database" 0 "warning: .*damaged" "$SWEEP" query --db damaged.sqlite "SELECT COUNT(*) FROM studies"
run_case "sweep plot warns about a damaged database" 0 "warning: .*damaged" "$SWEEP" plot tiny --db damaged.sqlite --out plot-damaged
cp tiny.sqlite damaged2.sqlite
dd if=/dev/urandom of=damaged2.sqlite bs=4096 seek=1 count=3 conv=notrunc 2>/dev/null
run_case "sweep run refuses a database with a damaged schema, pointing to .recover" 2 "\.recover" "$SWEEP" run tiny.json --db damaged2.sqlite

# A checkpoint whose bytes changed is not resumed: the run starts afresh, and the result is
# the uninterrupted run's, bit for bit.
results_of() {
  "$SWEEP" query --csv --db "$1" "SELECT r.run_id, printf('%!.17g|%!.17g|%!.17g', Vavg, G, speed), hex(f.state) FROM results r LEFT JOIN final_states f USING (run_id) ORDER BY r.run_id"
}
# 60 s simulated (1.5 s of running): long enough that a poll on a loaded machine sees its checkpoint
# before the run ends and the checkpoint goes.
cat >ckpt.json <<'JSON'
{"name": "ckpt", "kind": "hysteresis", "model": {"R_over_d": 5, "crowd_interval": 1},
 "run": {"steady_state": false, "equilibration_time": 30, "measurement_time": 30},
 "R_over_d": [5], "Cv": [0.5], "directions": ["forward"]}
JSON
run_case "clean run of the checkpoint study" 0 "" "$SWEEP" run ckpt.json --db clean.sqlite
"$SWEEP" run ckpt.json --db ckpt.sqlite --checkpoint-interval 0.1 >ck.txt 2>&1 &
pid=$!
if wait_for_count ckpt.sqlite "SELECT COUNT(*) FROM checkpoints" 1; then
  kill -TERM $pid
  wait $pid
  size=$(sqlite3 ckpt.sqlite "SELECT length(blob) FROM checkpoints")
  flip_byte ckpt.sqlite checkpoints blob "1 = 1" $((size / 2))
  run_case "a damaged checkpoint: the run restarts" 0 "" "$SWEEP" run ckpt.json --db ckpt.sqlite
  if [ "$(results_of ckpt.sqlite)" = "$(results_of clean.sqlite)" ]; then pass "  ... and its result is the uninterrupted run's, bit for bit"; else fail "a damaged checkpoint was resumed"; fi
else
  kill $pid 2>/dev/null
  wait $pid
  fail "no checkpoint appeared: $(cat ck.txt)"
fi
# A damaged final state: the run that starts from it is blocked with the reason.
cp tiny.sqlite blocked.sqlite
parent=$(sqlite3 blocked.sqlite "SELECT run_id FROM runs WHERE Cv = 0.5 AND R_over_d = 4")
child=$(sqlite3 blocked.sqlite "SELECT run_id FROM runs WHERE Cv = 2 AND R_over_d = 4")
flip_byte blocked.sqlite final_states state "run_id = '$parent'" 201
sqlite3 blocked.sqlite "DELETE FROM results WHERE run_id = '$child'; DELETE FROM final_states WHERE run_id = '$child'; DELETE FROM samples WHERE run_id = '$child'; DELETE FROM profiles WHERE run_id = '$child'; DELETE FROM histograms WHERE run_id = '$child'; DELETE FROM msd WHERE run_id = '$child'; UPDATE runs SET status = 'pending' WHERE run_id = '$child'"
run_case "a damaged parent state blocks its dependant with the reason" 1 "blocked: .*damaged" "$SWEEP" run tiny.json --db blocked.sqlite
run_case "  ... recorded as blocked" 0 "checksum" "$SWEEP" query --csv --db blocked.sqlite "SELECT status, error FROM runs WHERE run_id = '$child'"

echo "== a full disk is a fault, not a failure"
cp tiny.sqlite full.sqlite
limit=$(( $(stat -c %s full.sqlite) / 1024 + 64 ))  # 1 kB blocks: room for a run or two
code=0
(trap '' XFSZ; ulimit -f $limit; exec "$SWEEP" run slow.json --db full.sqlite --jobs 1 --checkpoint-interval 0.05) >full.txt 2>&1 || code=$?
if [ $code -eq 2 ] && grep -q "disk I/O error\|database or disk is full\|File too large" full.txt; then pass "a full disk stops the run with exit 2 naming the error"; else fail "full disk: exit $code: $(head -c 600 full.txt)"; fi
run_case "  ... and no run is marked failed" 0 "^0$" "$SWEEP" query --csv --db full.sqlite "SELECT COUNT(*) FROM runs WHERE status = 'failed'"
run_case "  ... and a session with room finishes the study" 0 "" "$SWEEP" run slow.json --db full.sqlite --jobs 2

echo "== $failed failed"
[ $failed -eq 0 ]
