#!/usr/bin/env bash
# Fault injection, second part: what a hostile user tried against outputs (--out), the
# writer lock (hard links, bind mounts), the dry run, counts and seeds, stdout errors,
# refused databases, signals and messages, through the built binary. Each case takes well
# under a second. Each prints "ok" or "FAIL"; the script exits 1 if any failed. Cases that
# need root (a device node, a bind mount) skip with a message elsewhere.
#   usage: fault_injection_hostile.sh path/to/sweep
set -u
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
SWEEP=$(realpath "$1")
WORK=$(mktemp -d)
trap 'umount "$WORK/bind" 2>/dev/null; rm -rf "$WORK"' EXIT
cd "$WORK"
source "$HERE/fault_cases.sh"
sum() { sha256sum "$1" | cut -d' ' -f1; }
unchanged() {  # NAME FILE SUM
  if [ "$(sum "$2")" = "$3" ]; then pass "$1"; else fail "$1: $2 changed"; fi
}

cat >tiny.json <<'JSON'
{"name": "tiny", "kind": "hysteresis", "model": {"R_over_d": 4, "crowd_interval": 1},
 "run": {"steady_state": false, "equilibration_time": 0.5, "measurement_time": 0.5},
 "R_over_d": [4], "Cv": [0.5, 2], "directions": ["forward"]}
JSON
run_case "a first session fills r.db" 0 "" "$SWEEP" run tiny.json --db r.db
RUN=$("$SWEEP" query --csv --db r.db "SELECT run_id FROM runs LIMIT 1" | tail -1)
DB=$(sum r.db)

echo "== --out never replaces what it must not"
# Each case on its own copy v.db of the database, which must come out byte for byte unchanged.
protected_case() {  # NAME OUT [--force]: export from v.db to OUT (set up by the caller)
  local name=$1 out=$2
  shift 2
  run_case "$name" 2 "database being read" "$SWEEP" export "$RUN" --db v.db --out "$out" "$@"
  unchanged "  ... and the database is byte for byte unchanged" v.db "$DB"
  cp r.db v.db
}
cp r.db v.db
protected_case "export --out the database itself is refused" v.db
protected_case "  ... even with --force" v.db --force
ln v.db hard.db
protected_case "export --out a hard link of the database is refused" hard.db --force
rm hard.db
ln -s v.db soft.db
protected_case "export --out a symlink to the database is refused" soft.db --force
protected_case "export --out ./v.db is refused" ./v.db --force
echo old >existing.xyz
run_case "export --out an existing file is refused without --force" 2 "exists; --force replaces it" "$SWEEP" export "$RUN" --db r.db --out existing.xyz
[ "$(cat existing.xyz)" = old ] && pass "  ... and the file is kept" || fail "an existing --out file was replaced without --force"
run_case "export --out an existing file with --force replaces it" 0 "wrote" "$SWEEP" export "$RUN" --db r.db --out existing.xyz --force
echo old >target.xyz
ln -s target.xyz link.xyz
run_case "export --out a symlink with --force writes through it" 0 "wrote" "$SWEEP" export "$RUN" --db r.db --out link.xyz --force
if [ -L link.xyz ] && grep -q "Properties=" target.xyz; then pass "  ... the link stays, its target holds the XYZ"; else fail "the symlink was replaced: $(ls -l link.xyz)"; fi
mkfifo pipe.xyz
(timeout 20 cat pipe.xyz >from-fifo.txt) &
reader=$!
run_case "export --out a FIFO writes into it" 0 "wrote" timeout 10 "$SWEEP" export "$RUN" --db r.db --out pipe.xyz
wait $reader
if [ -p pipe.xyz ] && grep -q "Properties=" from-fifo.txt; then pass "  ... the FIFO is still a FIFO and its reader got the XYZ"; else fail "FIFO: $(ls -l pipe.xyz)"; fi
# /dev/fd/1 rather than /dev/stdout: a sweep that renames over its --out (as before) must
# not be able to replace a node of /dev on the machine running this suite.
"$SWEEP" export "$RUN" --db r.db --out /dev/fd/1 >stdout.txt 2>stdout.err
code=$?
if [ $code -eq 0 ] && grep -q "Properties=" stdout.txt && grep -q "^wrote" stdout.txt; then pass "export --out /dev/fd/1 writes to stdout"; else fail "export --out /dev/fd/1: exit $code: $(head -c 300 stdout.err)"; fi
run_case "export --out /dev/fd/1 redirected to the database is refused" 2 "database being read" sh -c "\"$SWEEP\" export $RUN --db v.db --out /dev/fd/1 >>v.db"
unchanged "  ... and the database is unchanged" v.db "$DB"
cp r.db v.db
run_case "export --out '' says so" 2 "--out is empty" "$SWEEP" export "$RUN" --db r.db --out ""
mkdir afolder
run_case "export --out a folder is refused" 2 "is a folder" "$SWEEP" export "$RUN" --db r.db --out afolder --force
if mknod fulldev c 1 7 2>/dev/null; then
  run_case "export --out a device node is refused" 2 "is a device" "$SWEEP" export "$RUN" --db r.db --out fulldev --force
  [ -c fulldev ] && pass "  ... and it is still a device" || fail "the device node was replaced: $(ls -l fulldev)"
else
  echo "skip device node: mknod needs root"
fi
printf '{"model": {"R_over_d": 4}, "run": {"steady_state": false, "equilibration_time": 0.1, "measurement_time": 0.1, "sample_interval": 0.05}}' >short.json
mkdir -p simout && echo old >simout/summary.json
run_case "simulate into a folder holding an earlier run's files is refused before the run" 2 "exists; --force" "$SWEEP" simulate short.json --out simout
[ "$(cat simout/summary.json)" = old ] && pass "  ... and they are kept" || fail "simulate replaced a file without --force"
run_case "simulate --force replaces them" 0 "wrote" "$SWEEP" simulate short.json --out simout --force
mkdir -p simfifo && mkfifo simfifo/summary.json
(timeout 20 cat simfifo/summary.json >sim-fifo.txt) &
reader=$!
run_case "simulate writes into a FIFO in its folder" 0 "wrote" timeout 20 "$SWEEP" simulate short.json --out simfifo --force
wait $reader
if [ -p simfifo/summary.json ] && grep -q Vavg sim-fifo.txt; then pass "  ... which stays a FIFO"; else fail "simulate FIFO: $(ls -l simfifo)"; fi

echo "== one writer per database file"
cat >slow.json <<'JSON'
{"name": "slow", "kind": "hysteresis", "model": {"R_over_d": 6, "crowd_interval": 1},
 "run": {"steady_state": false, "equilibration_time": 4, "measurement_time": 4},
 "R_over_d": [6], "Cv": [0.5, 1, 2, 4], "directions": ["forward"]}
JSON
cp r.db w.db
"$SWEEP" run slow.json --db w.db --jobs 1 --checkpoint-interval 0.2 >slow.txt 2>&1 &
writer=$!
for _ in $(seq 600); do
  "$SWEEP" status --db w.db 2>/dev/null | grep -q "is writing to it now" && break
  sleep 0.1
done
# Links made while it writes (`ln a.db b.db`): each name would have its own WAL.
ln w.db w-hard.db
mkdir -p other && ln w.db other/w-hard2.db
run_case "a hard link to the database meets the writer lock" 2 "another .sweep run. is writing" "$SWEEP" run slow.json --db w-hard.db
run_case "a hard link in another folder meets the writer lock" 2 "another .sweep run. is writing" "$SWEEP" run slow.json --db other/w-hard2.db
run_case "a reader through a hard link of a WAL-mode database is refused" 2 "hard links" "$SWEEP" status --db w-hard.db
mkdir -p bind
if mount --bind "$WORK" bind 2>/dev/null; then
  run_case "a bind mount of the database's folder meets the writer lock" 2 "another .sweep run. is writing" "$SWEEP" run slow.json --db bind/w.db
  umount bind
else
  echo "skip bind mount: mount --bind needs root"
fi
kill -TERM $writer
wait $writer
[ ! -e w-hard.db-wal ] && pass "  ... and no second WAL was made" || fail "a second name got a WAL: $(ls w-hard.db*)"
run_case "  ... and a writer through either name is refused while it has two" 2 "hard links" "$SWEEP" run slow.json --db w.db
rm w-hard.db other/w-hard2.db
run_case "  ... and with one name again the database is intact" 0 "^ok$" "$SWEEP" query --csv --db w.db "PRAGMA integrity_check"

echo "== the dry run never aborts"
cat >blowup.json <<'JSON'
{"name": "blowup", "kind": "hysteresis", "model": {"R_over_d": 4, "Cv": 1e6, "beta": 1e6, "alpha": 1e9},
 "run": {"steady_state": false, "equilibration_time": 0.5, "measurement_time": 0.5},
 "R_over_d": [4], "Cv": [1e6], "directions": ["forward"]}
JSON
run_case "a blow-up while the dry run times throughput is a message" 0 "throughput unknown: timing a run of" "$SWEEP" run blowup.json --dry-run --db none.db
run_case "  ... with --jobs 1 too" 0 "throughput unknown" "$SWEEP" run blowup.json --dry-run --jobs 1 --db none.db

echo "== counts, seeds and placements bounded at validation"
study() {  # FILE MODEL_JSON RUN_JSON EXTRA
  printf '{"name": "s", "kind": "hysteresis", "model": {"R_over_d": 4%s}, "run": {"steady_state": false, "equilibration_time": 0.5, "measurement_time": 0.5%s}, "R_over_d": [4], "Cv": [1], "directions": ["forward"]%s}' "${2:-}" "${3:-}" "${4:-}" >"$1"
}
study seeds.json "" "" ', "seeds": [9007199254740993, 9007199254740994]'
run_case "seeds above 2^53 are refused" 2 "seeds/0.*at most 2\^53" "$SWEEP" run seeds.json --dry-run --db none.db
study seed63.json ', "seed": 9223372036854775807' ""
run_case "seed 2^63-1 in the model is refused" 2 "/model/seed" "$SWEEP" run seed63.json --dry-run --db none.db
study seedok.json "" "" ', "seeds": [9007199254740992, 1]'
run_case "seed 2^53 is allowed" 0 "" "$SWEEP" run seedok.json --dry-run --db none.db
study bins.json "" ', "profile_bins": 2e9'
run_case "profile_bins 2e9 is refused" 2 "profile_bins.*in \[1, 10000\]" "$SWEEP" run bins.json --dry-run --db none.db
study hbins.json "" ', "histogram_bins": 1000000'
run_case "histogram_bins 1e6 is refused" 2 "histogram_bins" "$SWEEP" run hbins.json --dry-run --db none.db
printf '{"name": "p", "kind": "hysteresis", "model": {"R_over_d": 1, "density": 4}, "run": {"steady_state": false, "equilibration_time": 0.5, "measurement_time": 0.5}, "R_over_d": [1], "Cv": [1], "directions": ["forward"]}' >place.json
run_case "a placement that cannot succeed is refused" 2 "cannot be placed" "$SWEEP" run place.json --db place.db
[ ! -e place.db ] && pass "  ... before the database is created" || fail "the refused placement created place.db"
printf '{"name": "d", "kind": "hysteresis", "model": {"R_over_d": 4, "Cv": 1, "Cv": 2}, "R_over_d": [4], "Cv": [1]}' >dup.json
run_case "a duplicate JSON key is refused" 2 "/model/Cv: appears twice" "$SWEEP" run dup.json --dry-run --db none.db
printf '{"name": "s", "kind": "hysteresis", "model": {"R_over_d": 4}, "run": {"steady_state": true, "measurement_time": 0.5}, "R_over_d": [4], "Cv": [1]}' >steady.json
run_case '"steady_state": true is refused' 2 "steady_state: = true" "$SWEEP" run steady.json --dry-run --db none.db
run_case '--db "   " is refused' 2 "only spaces" "$SWEEP" run tiny.json --db "   "
run_case '--db "x.db " is refused' 2 "ends with a space" "$SWEEP" run tiny.json --db "x.db "
[ ! -e "x.db " ] && [ ! -e "   " ] && pass "  ... and no oddly named database made" || fail "an oddly named database was made"
study neg.json ', "beta": -0.0' ""
study pos.json ', "beta": 0' ""
"$SWEEP" run neg.json --db zero.db >/dev/null 2>&1
run_case "beta -0.0 and 0 are one run" 0 "1 were already done" "$SWEEP" run pos.json --db zero.db
for args in "--N 0" "--N -5" "--steps -1" "--steps 0" "--warmup -1"; do
  # shellcheck disable=SC2086
  run_case "bench $args is refused" 2 "must be" "$SWEEP" bench $args
done
"$SWEEP" bench --accuracy --equilibration -1 >eq.txt 2>&1
code=$?
if [ $code -eq 2 ] && [ "$(wc -c <eq.txt)" -lt 300 ]; then pass "bench --equilibration -1: a short message"; else fail "bench --equilibration -1: exit $code: $(head -c 300 eq.txt)"; fi
cat >imp.json <<'JSON'
{"name": "imp", "kind": "impulse_bisection", "model": {"density": 3, "beta": 0.01, "R_over_d": 4},
 "run": {"steady_state": false, "equilibration_time": 2, "measurement_time": 2, "sample_interval": 0.25},
 "Cv": {"forward": 10}, "directions": ["forward", "backward"], "base": {"backward_from_Cv": 1},
 "modes": ["dispersed"], "u": [1], "probe": {"duration": 2, "measure": 1, "ordered_V": 0.2},
 "fraction": {"low": 0, "high": 1, "tolerance": 0.3}}
JSON
run_case "impulse Cv with one direction's value is refused" 2 "/Cv/backward: missing" "$SWEEP" run imp.json --dry-run --db none.db
sed -e 's/"Cv": {"forward": 10}/"Cv": 2/' -e 's/"tolerance": 0.3/"tolerance": 1e-300/' imp.json >tol.json
run_case "a fraction tolerance finer than one agent is refused" 2 "tolerance.*>= 1/N" "$SWEEP" run tol.json --dry-run --db none.db
[ ! -e none.db ] && pass "refused studies created no database" || fail "a refused study created none.db"

echo "== stdout errors"
if [ -w /dev/full ]; then
  run_case "query > /dev/full: exit 2" 2 "cannot write to stdout" sh -c "\"$SWEEP\" query --db r.db 'SELECT * FROM runs' >/dev/full"
  run_case "status > /dev/full: exit 2" 2 "cannot write to stdout" sh -c "\"$SWEEP\" status --db r.db >/dev/full"
  run_case "schema > /dev/full: exit 2" 2 "cannot write to stdout" sh -c "\"$SWEEP\" schema study >/dev/full"
else
  echo "skip stdout errors: no /dev/full"
fi

echo "== a refused database is never written"
refused() {  # NAME FILE PATTERN
  local before
  before=$(sum "$2")
  run_case "$1" 2 "$3" "$SWEEP" run tiny.json --db "$2"
  unchanged "  ... and the file is byte for byte unchanged" "$2" "$before"
  [ ! -e "$2-wal" ] && pass "  ... no WAL made" || fail "a refused database got a WAL"
}
cp r.db v99.db && sqlite3 v99.db "PRAGMA user_version = 99"
refused "schema version 99 is refused" v99.db "schema version 99 is newer"
sqlite3 meta-only.db "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT); PRAGMA user_version = 3"
refused "user_version 3 with only a meta table is refused" meta-only.db "no 'studies' table"
cp r.db uv0.db && sqlite3 uv0.db "PRAGMA user_version = 0"
refused "user_version 0 with meta 3 is refused with what is wrong" uv0.db "user_version is 0 but meta"

echo "== signals: exit 130 in every subcommand, from the start"
for sig in TERM HUP INT; do
  "$SWEEP" run tiny.json --dry-run --db none.db >/dev/null 2>&1 &
  pid=$!
  sleep 0.15
  kill -$sig $pid
  wait $pid
  code=$?
  [ $code -eq 130 ] && pass "SIG$sig during --dry-run: exit 130" || fail "SIG$sig during --dry-run: exit $code"
done
# As soon as main's handler is in (SigCgt in /proc), before `sweep run` has its own (it had
# 143 there): the signal lands at the earliest moment the process can answer it, however
# long the loader takes on a loaded machine.
handles_term() {  # pid: is it sweep (not the shell before exec), with a SIGTERM handler?
  local mask
  [ "$(readlink "/proc/$1/exe")" = "$(readlink -f "$SWEEP")" ] || return 1
  mask=$(awk '/^SigCgt:/ {print $2}' "/proc/$1/status" 2>/dev/null)
  [ -n "$mask" ] && (((16#$mask >> 14) & 1))
}
rm -f early.db*
"$SWEEP" run tiny.json --db early.db >/dev/null 2>&1 &
pid=$!
for _ in $(seq 5000); do handles_term $pid && break; done
kill -TERM $pid
wait $pid
code=$?
[ $code -eq 130 ] && pass "SIGTERM at the start of sweep run: exit 130" || fail "SIGTERM at the start of sweep run: exit $code"

echo "== messages"
run_case "--set model.beta=1e400 says number overflow" 2 "number overflow" "$SWEEP" run tiny.json --dry-run --db none.db --set model.beta=1e400
run_case "query: a trailing comment is no second statement" 0 "^1$" "$SWEEP" query --csv --db r.db "select 1; -- note"
run_case "query: a trailing block comment too" 0 "^1$" "$SWEEP" query --csv --db r.db "select 1 /* a */ ; /* b */"
run_case "query: a second statement is still refused" 2 "one SQL statement" "$SWEEP" query --db r.db "select 1; select 2"
run_case "query: pragma_table_info('runs') reads" 0 "run_id" "$SWEEP" query --db r.db "SELECT name FROM pragma_table_info('runs')"
run_case "query: pragma_journal_mode('wal') is still refused" 2 "" "$SWEEP" query --db r.db "SELECT * FROM pragma_journal_mode('wal')"
unchanged "  ... and the database is unchanged" r.db "$DB"
"$SWEEP" query --csv --db r.db "SELECT run_id, Vavg, Vavg_err FROM results ORDER BY run_id" >csv.txt
if python3 - r.db csv.txt <<'PY'
import csv, sqlite3, sys
stored = {r[0]: r[1:] for r in sqlite3.connect(sys.argv[1]).execute("SELECT run_id, Vavg, Vavg_err FROM results")}
rows = list(csv.reader(open(sys.argv[2])))[1:]
assert rows and all(tuple(float(x) for x in r[1:]) == stored[r[0]] for r in rows), rows
PY
then pass "query --csv REALs read back exactly"; else fail "query --csv REALs do not read back as stored: $(head -3 csv.txt)"; fi

echo "== a drum's grains: N or fill, not both"
printf '{"scenario": {"kind": "drum", "D": 0.1, "fill": 0.4, "N": 50, "rpm": 2}, "run": {"max_turns": 0.1, "measurement_turns": 1}}' >fillN.json
run_case "a drum with fill and N is refused, naming both" 2 "fillN.json: /scenario/N: give the grains either as 'N' .* or as 'fill' .*N = 50 would set the count and fill = 0.4 be ignored" "$SWEEP" simulate fillN.json --out fillN
[ ! -e fillN ] && pass "  ... and nothing is written" || fail "simulate wrote $(ls fillN) for a refused drum"
printf '{"name": "fillN", "kind": "grid", "scenario": {"kind": "drum", "D": 0.1, "fill": 0.4, "rpm": 2}, "axes": {"N": [50, 60]}}' >fillN-grid.json
run_case "a grid sweeping N over a base fill is refused" 2 "fillN-grid.json: /axes/N.*give the grains either as 'N'" "$SWEEP" run fillN-grid.json --db fillN.db
[ ! -e fillN.db ] && pass "  ... and no database is made" || fail "sweep run made fillN.db for a refused grid"

echo "== state files whose walls contradict d"
printf '{"model": {"R_over_d": 4}, "run": {"steady_state": false, "equilibration_time": 0.05, "measurement_time": 0.05, "sample_interval": 0.05}}' >d05.json
"$SWEEP" simulate d05.json --out d05 >/dev/null 2>&1
printf '{"model": {"d": 0.1}}' >d01.json
printf '{"model": {"d": 2, "N": 10}}' >d2.json
run_case "sweep forces: walls d/2 = 0.25 m apart against d = 0.1 m are refused" 2 "state.csv:[0-9]+ and .*state.csv:[0-9]+: neighbouring wall particles 0.2[0-9]* m apart, more than the model's d = 0.1 m" "$SWEEP" forces d01.json --state d05/state.csv
run_case "sweep forces: agents half inside walls of d = 2 m are refused" 2 "state.csv:[0-9]+: agent at distance .* less than d/2 = 1 m from the wall ring" "$SWEEP" forces d2.json --state d05/state.csv
run_case "sweep simulate --initial refuses them too" 2 "neighbouring wall particles" "$SWEEP" simulate d01.json --initial d05/state.csv --out d01
run_case "sweep forces takes the state with its own d" 0 "^index,fx,fy" "$SWEEP" forces d05.json --state d05/state.csv

echo "== $failed failed"
[ $failed -eq 0 ]
